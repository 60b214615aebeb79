// FACET_API marks what libfacet.so exports: the declarations of include/facet/, and nothing of
// facet's internals, which are built with hidden visibility (CMakeLists.txt). The Windows build
// is static, where the mark means nothing.
#pragma once

#if defined(_WIN32)
#define FACET_API
#else
#define FACET_API __attribute__((visibility("default")))
#endif
