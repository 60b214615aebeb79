# Cross-compiling facet for 64-bit Windows with Debian's MinGW-w64 (preset "windows"). The posix
# thread model is needed for std::thread in g++ 12 (the win32 one has none), and -static links
# libstdc++, libgcc and winpthread in, so facet.exe runs on a bare Windows (or Wine) alone.
set(CMAKE_SYSTEM_NAME Windows)
set(CMAKE_SYSTEM_PROCESSOR x86_64)
set(mingw_prefix x86_64-w64-mingw32)
set(CMAKE_C_COMPILER ${mingw_prefix}-gcc-posix)
set(CMAKE_CXX_COMPILER ${mingw_prefix}-g++-posix)
set(CMAKE_RC_COMPILER ${mingw_prefix}-windres)
set(CMAKE_FIND_ROOT_PATH /usr/${mingw_prefix})
# Programs come from the host; libraries and headers only from the MinGW tree, so nothing built
# for Linux is ever linked in (the header-only libraries are added by CMakeLists.txt on purpose).
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_EXE_LINKER_FLAGS_INIT "-static")
