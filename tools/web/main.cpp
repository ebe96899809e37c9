// raymcl-web: a live view of the localizer in a browser (README.md "Programs"): HTTP and a
// WebSocket (Boost.Beast) serving one page that shows the map slice, particles, estimate,
// trajectory, status, time plots and depth, and sets RAYMCL_INIT by click-and-drag; or a recorded
// run.
#include <atomic>
#include <iostream>
#include <memory>

#include "bus_listener.hpp"
#include "command_line.hpp"
#include "depth_comparison.hpp"
#include "http_server.hpp"
#include "map_scene.hpp"
#include "net.hpp"
#include "recorded_run.hpp"
#include "server_context.hpp"
#include "view_hub.hpp"
#include "web_options.hpp"

using namespace raymcl;
using namespace raymcl::web;
namespace net = boost::asio;

namespace {

constexpr const char* kProgram = "raymcl-web";
/// Bus events waiting for the server thread beyond which new ones are dropped (and counted):
/// a stalled server must not queue the bus without bound.
constexpr int kMaxPendingBusEvents = 512;

int serve(const WebOptions& options) {
  const service::LocalizerConfig& config = options.config;
  MapScene scene(config, options.free_space);
  const LikelihoodParams& lp = config.filter.likelihood;
  const DepthComparison depth(scene.map(), config.intrinsics, config.decimation, lp.d_min, lp.d_max,
                              config.T_body_cam);
  std::unique_ptr<RecordedRun> run;
  if (!options.log_path.empty())
    run = std::make_unique<RecordedRun>(options.log_path, config, viewer_wire_limits());

  net::io_context io(1);
  ServerStats stats;
  ConnectionRegistry connections;
  ViewHub* hub_for_bus = nullptr;
  std::unique_ptr<BusListener> bus;
  auto pending = std::make_shared<std::atomic<int>>(0);
  if (!run) {
    BusListenerSettings settings;
    settings.depth_hz = options.rates.depth_hz;
    settings.wire = viewer_wire_limits();
    BusListener* bus_raw = nullptr;
    bus = std::make_unique<BusListener>(config, depth, settings, [&, pending](BusEvent&& event) {
      if (pending->load() >= kMaxPendingBusEvents) return bus_raw->count_dropped_event();
      ++*pending;
      net::post(io, [&hub_for_bus, pending, e = std::move(event)]() mutable {
        --*pending;
        hub_for_bus->on_bus_event(std::move(e));
      });
    });
    bus_raw = bus.get();
  }
  ViewHub hub(io, options, scene, depth, bus.get(), run.get(), stats);
  hub_for_bus = &hub;
  const double started = steady_seconds();
  ServerContext ctx{options, stats, hub, connections, [&] {
                      stats.connections_open = static_cast<std::int64_t>(connections.size());
                      return stats_json(stats, hub.bus_counters(), steady_seconds() - started);
                    }};
  const net::ip::tcp::endpoint endpoint(net::ip::make_address(options.bind_address),
                                        static_cast<unsigned short>(options.port));
  auto listener = std::make_shared<Listener>(io, endpoint, ctx);

  net::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) {
    if (ec) return;
    // Stop taking work, then close every connection: their operations end, the sessions go,
    // and io.run() returns with everything still alive that they refer to.
    listener->stop();
    if (bus) bus->stop();
    hub.stop();
    connections.abort_all();
  });

  if (!options.quiet) {
    const std::string shown =
        endpoint.address().is_v6() ? "[" + options.bind_address + "]" : options.bind_address;
    std::cerr << kProgram << ": http://" << shown << ":" << listener->port() << "/  map "
              << scene.name()
              << (run ? "  recorded run " + options.log_path
                      : "  LCM " +
                            (config.lcm_url.empty() ? std::string("default URL") : config.lcm_url))
              << (options.read_only ? "  read-only" : "") << "\n";
  }
  hub.start();
  listener->run();
  if (bus) bus->start();
  io.run();
  if (bus) bus->stop();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  WebOptions options;
  if (const auto code =
          tools::parse_command_line<UsageError>(kProgram, parse_web_options, argc, argv, options))
    return *code;
  try {
    return serve(options);
  } catch (const std::exception& e) {
    return tools::report_error(kProgram, e.what(), 1);
  }
}
