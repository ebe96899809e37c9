#include "devtools.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "json_text.hpp"
#include "text_format.hpp"

namespace raymcl::test {

std::string find_chromium() {
  if (const char* env = std::getenv("RAYMCL_CHROMIUM"); env != nullptr && *env != '\0')
    return access(env, X_OK) == 0 ? env : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = dirs.find(':', start);
    const std::string dir =
        dirs.substr(start, end == std::string::npos ? std::string::npos : end - start);
    for (const char* name : {"chromium", "chromium-browser"}) {
      const std::string candidate = dir + "/" + name;
      if (!dir.empty() && access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

Chromium::Chromium(const std::string& binary, const std::string& dir, int debug_port, int width,
                   int height) {
  process_ = std::make_unique<ChildProcess>(
      std::vector<std::string>{
          binary, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
          "--disable-background-networking", "--disable-component-update", "--disable-sync",
          "--disable-dev-shm-usage", "--user-data-dir=" + dir + "/chromium-profile",
          "--remote-debugging-port=" + std::to_string(debug_port),
          tools::format("--window-size=%d,%d", width, height), "about:blank"},
      dir + "/chromium.log");
  // The page target's DevTools WebSocket, from the HTTP endpoint.
  std::string page_url;
  const bool up = wait_until(
      [&] {
        const HttpReply r = http_get(debug_port, "/json/list");
        if (r.status != 200) return false;
        std::string error;
        const auto targets = tools::parse_json(r.body, error);
        if (!targets || !targets->is_array()) return false;
        for (const tools::JsonValue& t : targets->items()) {
          const tools::JsonValue* type = t.find("type");
          const tools::JsonValue* ws = t.find("webSocketDebuggerUrl");
          if (type && ws && type->as_string() == "page") page_url = ws->as_string();
        }
        return !page_url.empty();
      },
      60.0);
  if (!up) throw std::runtime_error("chromium did not start: " + process_->output());
  const std::string prefix = "ws://127.0.0.1:" + std::to_string(debug_port);
  if (page_url.rfind(prefix, 0) != 0)
    throw std::runtime_error("unexpected DevTools URL " + page_url);
  cdp_ = std::make_unique<WebSocketClient>("127.0.0.1", debug_port, page_url.substr(prefix.size()));
  call("Page.enable");
  call("Runtime.enable");
  call("Emulation.setDeviceMetricsOverride",
       tools::format("{\"width\":%d,\"height\":%d,\"deviceScaleFactor\":1,\"mobile\":false}", width,
                     height));
}

Chromium::~Chromium() {
  cdp_.reset();
  if (process_) process_->stop(SIGTERM, 10.0);
}

std::string Chromium::output() const { return process_ ? process_->output() : ""; }

tools::JsonValue Chromium::call(const std::string& method, const std::string& params_json,
                                double timeout_s) {
  const int id = next_id_++;
  if (!cdp_->send(tools::format("{\"id\":%d,\"method\":%s,\"params\":%s}", id,
                                tools::json_string(method).c_str(), params_json.c_str())))
    throw std::runtime_error("DevTools connection lost (" + method + ")");
  // Events arrive in between; the reply carries our id.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    const auto m = cdp_->read(1.0);
    if (!m) {
      if (!cdp_->open()) throw std::runtime_error("DevTools connection lost (" + method + ")");
      continue;
    }
    std::string error;
    auto json = tools::parse_json(m->data, error);
    if (!json) continue;
    const tools::JsonValue* reply_id = json->find("id");
    if (reply_id == nullptr || reply_id->as_number() != id) continue;
    if (const tools::JsonValue* e = json->find("error")) {
      const tools::JsonValue* message = e->find("message");
      throw std::runtime_error(method + ": " + (message ? message->as_string() : "error"));
    }
    const tools::JsonValue* result = json->find("result");
    return result ? *result : tools::JsonValue::object({});
  }
  throw std::runtime_error(method + ": no reply in time");
}

tools::JsonValue Chromium::evaluate(const std::string& expression) {
  const tools::JsonValue r =
      call("Runtime.evaluate", "{\"expression\":" + tools::json_string(expression) +
                                   ",\"returnByValue\":true,\"awaitPromise\":true}");
  if (const tools::JsonValue* ex = r.find("exceptionDetails")) {
    const tools::JsonValue* text = ex->find("text");
    const tools::JsonValue* exception = ex->find("exception");
    const tools::JsonValue* desc = exception ? exception->find("description") : nullptr;
    throw std::runtime_error("JavaScript: " +
                             (desc   ? desc->as_string()
                              : text ? text->as_string()
                                     : "") +
                             " in: " + expression);
  }
  const tools::JsonValue* result = r.find("result");
  const tools::JsonValue* value = result ? result->find("value") : nullptr;
  return value ? *value : tools::JsonValue::null();
}

bool Chromium::wait_for(const std::string& expression, double timeout_s) {
  return wait_until(
      [&] {
        const tools::JsonValue v = evaluate("Boolean(" + expression + ")");
        return v.is_bool() && v.as_bool();
      },
      timeout_s);
}

void Chromium::navigate(const std::string& url) {
  call("Page.navigate", "{\"url\":" + tools::json_string(url) + "}");
}

std::string Chromium::screenshot_png() {
  const tools::JsonValue r = call("Page.captureScreenshot", "{\"format\":\"png\"}", 60.0);
  const tools::JsonValue* data = r.find("data");
  if (data == nullptr || !data->is_string()) throw std::runtime_error("no screenshot data");
  return base64_decode(data->as_string());
}

void Chromium::mouse(const char* type, double x, double y, int buttons, int click_count) {
  call(
      "Input.dispatchMouseEvent",
      tools::format("{\"type\":\"%s\",\"x\":%.2f,\"y\":%.2f,\"button\":\"%s\",\"buttons\":%d,"
                    "\"clickCount\":%d}",
                    type, x, y, std::string(type) == "mouseMoved" && buttons == 0 ? "none" : "left",
                    buttons, click_count));
}

void Chromium::click(double x, double y) {
  mouse("mouseMoved", x, y, 0, 0);
  mouse("mousePressed", x, y, 1, 1);
  mouse("mouseReleased", x, y, 0, 1);
}

void Chromium::wheel(double x, double y, double delta_y) {
  call("Input.dispatchMouseEvent",
       tools::format("{\"type\":\"mouseWheel\",\"x\":%.2f,\"y\":%.2f,\"deltaX\":0,\"deltaY\":%.2f}",
                     x, y, delta_y));
}

void Chromium::drag(double x0, double y0, double x1, double y1, int steps) {
  mouse("mouseMoved", x0, y0, 0, 0);
  mouse("mousePressed", x0, y0, 1, 1);
  for (int k = 1; k <= steps; ++k)
    mouse("mouseMoved", x0 + (x1 - x0) * k / steps, y0 + (y1 - y0) * k / steps, 1, 0);
  mouse("mouseReleased", x1, y1, 0, 1);
}

}  // namespace raymcl::test
