// The live view's server: the newest frame behind a mutex and a condition variable, one streaming
// response per watcher.
#include "scenes/render/live_view.hpp"

#include <fcntl.h>
#include <sys/socket.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "scenes/render/renderer.hpp"
// last: it brings <resolv.h>, whose _res macro breaks Eigen's headers after it
#include <httplib.h>

namespace graspsim::render {

struct LiveView::Impl {
  httplib::Server server;
  std::thread thread;
  int port = 0;
  std::mutex mutex;
  std::condition_variable fresh;
  std::shared_ptr<const std::string> jpeg;
  std::string state = "{}";
  std::uint64_t count = 0;
  bool stopping = false;

  void routes();
};

void LiveView::Impl::routes() {
  server.Get("/", [](const httplib::Request&, httplib::Response& res) { res.set_content(live_view_page(), "text/html; charset=utf-8"); });
  server.Get("/state.json", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard lock(mutex);
    res.set_header("Cache-Control", "no-store");
    res.set_content(state, "application/json");
  });
  server.Get("/frame.jpg", [this](const httplib::Request&, httplib::Response& res) {
    std::shared_ptr<const std::string> frame;
    {
      std::lock_guard lock(mutex);
      frame = jpeg;
    }
    if (!frame) {
      res.status = 503;
      res.set_content("no frame yet", "text/plain");
      return;
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(*frame, "image/jpeg");
  });
  server.Get("/stream.mjpg", [this](const httplib::Request&, httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    auto sent = std::make_shared<std::uint64_t>(0);
    res.set_content_provider("multipart/x-mixed-replace; boundary=graspsimframe", [this, sent](std::size_t, httplib::DataSink& sink) {
      std::shared_ptr<const std::string> frame;
      {
        std::unique_lock lock(mutex);
        // wake now and then to notice a watcher that left
        fresh.wait_for(lock, std::chrono::milliseconds(500), [&] { return stopping || count > *sent; });
        if (stopping) return false;
        if (count == *sent) return sink.is_writable();
        frame = jpeg;
        *sent = count;
      }
      const std::string head = "--graspsimframe\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(frame->size()) + "\r\n\r\n";
      return sink.write(head.data(), head.size()) && sink.write(frame->data(), frame->size()) && sink.write("\r\n", 2);
    });
  });
}

LiveView::LiveView(int port) : impl_(std::make_unique<Impl>()) {
  Impl& v = *impl_;
  v.routes();
  // httplib's default adds SO_REUSEPORT, with which a second server binds a port already
  // listened on and the kernel splits the connections between the two: address reuse only
  // close-on-exec as well, first thing after socket(): the listening socket must not stay open
  // in the programs a run starts (ffmpeg, gnuplot), where it would keep the port taken
  v.server.set_socket_options([](socket_t sock) {
    ::fcntl(sock, F_SETFD, ::fcntl(sock, F_GETFD) | FD_CLOEXEC);
    const int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  if (port == 0) {
    v.port = v.server.bind_to_any_port("127.0.0.1");
    if (v.port < 0) throw RenderError("--view: cannot listen on 127.0.0.1 at any port");
  } else {
    if (!v.server.bind_to_port("127.0.0.1", port))
      throw RenderError("--view " + std::to_string(port) + ": cannot listen on 127.0.0.1:" + std::to_string(port) +
                        " (in use? give another port, or 0 for any free one)");
    v.port = port;
  }
  v.thread = std::thread([&v] { v.server.listen_after_bind(); });
  // serving before the address is announced (and stop() only stops a running server)
  for (int i = 0; i < 5000 && !v.server.is_running(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

LiveView::~LiveView() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stopping = true;
  }
  impl_->fresh.notify_all();
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

int LiveView::port() const { return impl_->port; }

std::string LiveView::url() const { return "http://127.0.0.1:" + std::to_string(impl_->port) + "/"; }

void LiveView::publish(std::string jpeg, std::string state_json) {
  auto frame = std::make_shared<const std::string>(std::move(jpeg));
  {
    std::lock_guard lock(impl_->mutex);
    impl_->jpeg = std::move(frame);
    impl_->state = std::move(state_json);
    ++impl_->count;
  }
  impl_->fresh.notify_all();
}

std::uint64_t LiveView::frames() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->count;
}

}  // namespace graspsim::render
