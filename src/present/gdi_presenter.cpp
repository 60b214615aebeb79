// The native Windows back-end, as the seed renderer did it: a plain Win32 window whose frames
// are drawn with GDI StretchDIBits straight from the Framebuffer's memory. A BI_BITFIELDS
// header with R, G, B masks in facet's byte order (R lowest) lets GDI read RGBA bytes as they
// are, so nothing is converted or copied on facet's side. Compiled only on _WIN32.
#ifndef WIN32_LEAN_AND_MEAN
#define WIN32_LEAN_AND_MEAN
#endif
#ifndef NOMINMAX
#define NOMINMAX
#endif
#include <windows.h>
#include <windowsx.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "present/presenter.h"

namespace facet {
namespace {

constexpr const char* kWindowClass = "facet_view";

// Virtual-key codes: letters are their upper-case ASCII codes.
constexpr std::pair<WPARAM, Key> kKeyMap[] = {
    {'W', Key::kW},    {'A', Key::kA},        {'S', Key::kS},          {'D', Key::kD},
    {'Q', Key::kQ},    {'E', Key::kE},        {VK_LEFT, Key::kLeft},   {VK_RIGHT, Key::kRight},
    {VK_UP, Key::kUp}, {VK_DOWN, Key::kDown}, {VK_SHIFT, Key::kShift}, {VK_ESCAPE, Key::kEscape},
    {VK_F1, Key::kF1}, {VK_F12, Key::kF12},   {'P', Key::kP},          {'L', Key::kL},
    {'M', Key::kM},    {'T', Key::kT},        {'X', Key::kX},          {'H', Key::kH},
    {'R', Key::kR},
};

bool map_virtual_key(WPARAM vk, Key& key) {
  for (const auto& [from, to] : kKeyMap) {
    if (from == vk) {
      key = to;
      return true;
    }
  }
  return false;
}

// BITMAPINFO with room for the three BI_BITFIELDS masks after the header.
struct BitfieldsInfo {
  BITMAPINFOHEADER header;
  DWORD masks[3];
};

class GdiPresenter final : public Presenter {
 public:
  GdiPresenter(const std::string& title, int width, int height) {
    // Client pixels are screen pixels; without this Windows scales the window up on a high-DPI
    // screen and the frame is no longer shown 1:1.
    SetProcessDPIAware();
    HINSTANCE instance = GetModuleHandleA(nullptr);
    WNDCLASSA window_class{};
    window_class.style = CS_HREDRAW | CS_VREDRAW;
    window_class.lpfnWndProc = &GdiPresenter::window_proc;
    window_class.hInstance = instance;
    window_class.hCursor = LoadCursor(nullptr, IDC_ARROW);
    window_class.lpszClassName = kWindowClass;
    RegisterClassA(&window_class);  // fails harmlessly when a second window registers it again

    // The requested size is the client area, the frame's size; the border comes on top.
    const DWORD style = WS_OVERLAPPEDWINDOW;
    RECT rect{0, 0, width, height};
    AdjustWindowRect(&rect, style, FALSE);
    hwnd_ = CreateWindowExA(0, kWindowClass, title.c_str(), style, CW_USEDEFAULT, CW_USEDEFAULT,
                            rect.right - rect.left, rect.bottom - rect.top, nullptr, nullptr,
                            instance, this);
    if (!hwnd_) {
      throw std::runtime_error("CreateWindowEx failed (error " + std::to_string(GetLastError()) +
                               ")");
    }
    ShowWindow(hwnd_, SW_SHOW);
    UpdateWindow(hwnd_);
    SetForegroundWindow(hwnd_);
    update_client_size(hwnd_);
  }

  ~GdiPresenter() override {
    if (hwnd_) {
      SetWindowLongPtrA(hwnd_, GWLP_USERDATA, 0);
      DestroyWindow(hwnd_);
    }
  }

  bool poll(InputState& input) override {
    input_ = &input;
    MSG message;
    while (PeekMessageA(&message, nullptr, 0, 0, PM_REMOVE)) {
      TranslateMessage(&message);
      DispatchMessageA(&message);
    }
    input_ = nullptr;
    if (exposed_) input.exposed = true;
    exposed_ = false;
    input.width = client_width_;
    input.height = client_height_;
    if (closed_) input.quit = true;
    return !input.quit;
  }

  void present(const Framebuffer& frame) override {
    if (!hwnd_ || frame.width <= 0 || frame.height <= 0) return;
    BitfieldsInfo info{};
    info.header.biSize = sizeof(BITMAPINFOHEADER);
    info.header.biWidth = frame.width;
    info.header.biHeight = -frame.height;  // negative: rows top first, as facet stores them
    info.header.biPlanes = 1;
    info.header.biBitCount = 32;
    info.header.biCompression = BI_BITFIELDS;
    info.masks[0] = 0x000000FF;  // red: byte 0
    info.masks[1] = 0x0000FF00;  // green: byte 1
    info.masks[2] = 0x00FF0000;  // blue: byte 2 (byte 3, alpha, is ignored)
    HDC dc = GetDC(hwnd_);
    SetStretchBltMode(dc, COLORONCOLOR);
    StretchDIBits(dc, 0, 0, client_width_, client_height_, 0, 0, frame.width, frame.height,
                  frame.rgba8.data(), reinterpret_cast<const BITMAPINFO*>(&info), DIB_RGB_COLORS,
                  SRCCOPY);
    ReleaseDC(hwnd_, dc);
  }

 private:
  static LRESULT CALLBACK window_proc(HWND hwnd, UINT message, WPARAM wparam, LPARAM lparam) {
    if (message == WM_NCCREATE) {
      auto* create = reinterpret_cast<CREATESTRUCTA*>(lparam);
      SetWindowLongPtrA(hwnd, GWLP_USERDATA, reinterpret_cast<LONG_PTR>(create->lpCreateParams));
    }
    auto* self = reinterpret_cast<GdiPresenter*>(GetWindowLongPtrA(hwnd, GWLP_USERDATA));
    if (self) {
      LRESULT result = 0;
      if (self->handle(hwnd, message, wparam, lparam, result)) return result;
    }
    return DefWindowProcA(hwnd, message, wparam, lparam);
  }

  // True when the message is fully handled here.
  bool handle(HWND hwnd, UINT message, WPARAM wparam, LPARAM lparam, LRESULT& result) {
    Key key;
    switch (message) {
      case WM_KEYDOWN:
        if (input_ && map_virtual_key(wparam, key)) {
          input_->held[size_t(key)] = true;
          // Bit 30: the key was already down, i.e. this is auto-repeat.
          if (!(lparam & (1 << 30))) input_->pressed.push_back(key);
        }
        return true;
      case WM_KEYUP:
        if (input_ && map_virtual_key(wparam, key)) input_->held[size_t(key)] = false;
        return true;
      case WM_KILLFOCUS:
        // Keys held while the window loses focus never send their key-up.
        if (input_) input_->held.fill(false);
        return false;
      case WM_LBUTTONDOWN:
        SetCapture(hwnd);
        dragging_ = true;
        last_x_ = GET_X_LPARAM(lparam);
        last_y_ = GET_Y_LPARAM(lparam);
        return true;
      case WM_LBUTTONUP:
        ReleaseCapture();
        dragging_ = false;
        return true;
      case WM_MOUSEMOVE:
        if (dragging_) {
          const int x = GET_X_LPARAM(lparam), y = GET_Y_LPARAM(lparam);
          if (input_) {
            input_->drag_dx += float(x - last_x_);
            input_->drag_dy += float(y - last_y_);
          }
          last_x_ = x;
          last_y_ = y;
        }
        return true;
      case WM_MOUSEWHEEL:
        if (input_) input_->wheel += float(GET_WHEEL_DELTA_WPARAM(wparam)) / WHEEL_DELTA;
        return true;
      case WM_SIZE:
        update_client_size(hwnd);  // also sent from inside CreateWindowEx, before hwnd_ is set
        return true;
      case WM_ERASEBKGND:
        result = 1;  // the frame covers the whole client area; erasing first would flicker
        return true;
      case WM_PAINT: {
        PAINTSTRUCT paint;
        BeginPaint(hwnd, &paint);
        EndPaint(hwnd, &paint);
        exposed_ = true;  // the viewer presents the latest frame again on its next poll
        return true;
      }
      case WM_CLOSE:
        closed_ = true;
        return true;  // the destructor destroys the window, after the render thread has stopped
      default:
        return false;
    }
  }

  void update_client_size(HWND hwnd) {
    RECT client;
    if (GetClientRect(hwnd, &client)) {
      client_width_ = client.right - client.left;
      client_height_ = client.bottom - client.top;
    }
  }

  HWND hwnd_ = nullptr;
  InputState* input_ = nullptr;  // set while poll() dispatches messages
  int client_width_ = 0, client_height_ = 0;
  bool dragging_ = false;
  int last_x_ = 0, last_y_ = 0;
  bool exposed_ = false;
  bool closed_ = false;
};

}  // namespace

std::unique_ptr<Presenter> make_gdi_presenter(const std::string& title, int width, int height) {
  return std::make_unique<GdiPresenter>(title, width, height);
}

}  // namespace facet
