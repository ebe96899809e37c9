#pragma once
/// \file devtools.hpp
/// Headless Chromium driven over the Chrome DevTools Protocol (a WebSocket to its
/// --remote-debugging-port): load a page, evaluate JavaScript in it, take screenshots, and move
/// a real mouse (Input.dispatchMouseEvent), so that the tests use the page as a person does.
#include <memory>
#include <string>

#include "json_reader.hpp"
#include "web_test_support.hpp"

namespace raymcl::test {

/// Chromium to test with: $RAYMCL_CHROMIUM, else `chromium` on the PATH; "" when there is none.
std::string find_chromium();

/// Skips the test when Chromium is missing, except under CI=true, where it fails.
#define RAYMCL_REQUIRE_CHROMIUM(binary)                                        \
  const std::string binary = ::raymcl::test::find_chromium();                  \
  do {                                                                         \
    if (binary.empty()) {                                                      \
      if (::raymcl::test::running_in_ci())                                     \
        FAIL() << "CI=true: chromium not found (scripts/deps.sh installs it)"; \
      GTEST_SKIP() << "chromium not found (scripts/deps.sh installs it)";      \
    }                                                                          \
  } while (0)

class Chromium {
 public:
  /// Starts headless Chromium with a fresh profile in dir, a width × height viewport, and
  /// connects to its page; std::runtime_error when it does not come up.
  Chromium(const std::string& binary, const std::string& dir, int debug_port, int width = 1400,
           int height = 900);
  ~Chromium();

  /// A DevTools command; its "result" (std::runtime_error on a protocol error or timeout).
  tools::JsonValue call(const std::string& method, const std::string& params_json = "{}",
                        double timeout_s = 30.0);
  /// The value of a JavaScript expression in the page (std::runtime_error if it throws).
  tools::JsonValue evaluate(const std::string& expression);
  /// Polls a JavaScript expression until it is truthy; false after timeout_s.
  bool wait_for(const std::string& expression, double timeout_s);
  void navigate(const std::string& url);
  /// The viewport as PNG bytes.
  std::string screenshot_png();

  /// Mouse events at viewport (CSS pixel) coordinates, as a real mouse produces them.
  void mouse(const char* type, double x, double y, int buttons, int click_count);
  void click(double x, double y);
  /// A mouse wheel turn at (x, y); negative delta_y zooms in.
  void wheel(double x, double y, double delta_y);
  /// Press at (x0, y0), move in steps to (x1, y1) with the button held, release there.
  void drag(double x0, double y0, double x1, double y1, int steps = 8);

  /// What Chromium printed (on failures).
  std::string output() const;

 private:
  std::unique_ptr<ChildProcess> process_;
  std::unique_ptr<WebSocketClient> cdp_;
  int next_id_ = 1;
};

}  // namespace raymcl::test
