#pragma once
// The live view: a small web server on 127.0.0.1 (cpp-httplib) that serves the newest rendered
// frame as an MJPEG stream and a page showing it with the fingers' forces beside it.
//   GET /            the page (live_view_page.cpp)
//   GET /stream.mjpg multipart/x-mixed-replace JPEG frames, each as soon as it is published
//   GET /frame.jpg   the newest frame
//   GET /state.json  the newest frame's time and forces
// It runs on its own threads; publish() is called by the renderer's thread, never the tick's.
#include <memory>
#include <string>

namespace graspsim::render {

class LiveView {
 public:
  /// Listens on 127.0.0.1:port (0: any free port). Throws RenderError naming the port when it
  /// cannot (in use, not permitted).
  explicit LiveView(int port);
  ~LiveView();  ///< ends every stream and stops the server
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  int port() const;
  /// "http://127.0.0.1:PORT/".
  std::string url() const;
  /// Makes a frame (JPEG bytes) and its state (a JSON object) the newest.
  void publish(std::string jpeg, std::string state_json);
  /// Frames published so far.
  std::uint64_t frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The page's HTML (live_view_page.cpp).
const std::string& live_view_page();

}  // namespace graspsim::render
