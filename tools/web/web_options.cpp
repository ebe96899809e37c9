#include "web_options.hpp"

#include <boost/program_options.hpp>

#include "net.hpp"
#include "parse_options.hpp"
#include "raymcl/service/localizer_cli.hpp"

namespace raymcl::web {

namespace po = boost::program_options;

bool is_loopback_address(const std::string& address) {
  boost::system::error_code ec;
  const auto ip = boost::asio::ip::make_address(address, ec);
  return !ec && ip.is_loopback();
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw UsageError(what);
}

void check_rate(double hz, const char* flag) {
  require(std::isfinite(hz) && hz > 0.0 && hz <= 1000.0,
          std::string(flag) + " must be in (0, 1000] per second");
}

}  // namespace

std::optional<WebOptions> parse_web_options(int argc, const char* const* argv,
                                            std::string& help_out) {
  WebOptions o;
  ClientRates& r = o.rates;
  ServerLimits& l = o.limits;
  po::options_description options(
      "raymcl-web --map MESH | --config FILE  [--port 8080] [--bind ADDR] [--log OUT.lcm]\n"
      "live view of the localizer in a browser: http://ADDR:PORT/ (tools/web/README.md)");
  options.add_options()("help,h", "show this help")(
      "config", po::value<std::string>(),
      "localizer YAML (map, camera intrinsics, T_body_cam, channels)")(
      "map", po::value<std::string>(), "mesh of the building (overrides map.file of --config)")(
      "intrinsics", po::value<std::string>(),
      "W,H,FX,FY,CX,CY of the depth camera (overrides --config)")(
      "lcm-url", po::value<std::string>(), "LCM URL to listen and publish on (default: LCM's)")(
      "port", po::value<int>(&o.port)->default_value(o.port), "HTTP port (0 = any free port)")(
      "bind", po::value<std::string>(&o.bind_address)->default_value(o.bind_address),
      "address to listen on; not a loopback address only with --allow-remote")(
      "allow-remote", "allow a --bind other machines can reach (no encryption, no login)")(
      "read-only", "the page cannot publish RAYMCL_INIT")(
      "token", po::value<std::string>(&o.token),
      "RAYMCL_INIT from the page needs this token (page: ?token=T)")(
      "log", po::value<std::string>(&o.log_path),
      "show a recorded run (raymcl-replay --out-log) with a time slider")(
      "height", po::value<double>(), "map slice height z (m; default: follow the camera)")(
      "no-free-space", "do not shade the free space")(
      "estimate-rate", po::value<double>(&r.estimate_hz)->default_value(r.estimate_hz),
      "estimates per second per client, at most")(
      "particles-rate", po::value<double>(&r.particles_hz)->default_value(r.particles_hz),
      "particle clouds per second per client, at most")(
      "particles-max", po::value<int>(&r.particles_max)->default_value(r.particles_max),
      "particles per cloud sent, at most")(
      "depth-rate", po::value<double>(&r.depth_hz)->default_value(r.depth_hz),
      "depth image pairs per second per client, at most")(
      "status-rate", po::value<double>(&r.status_hz)->default_value(r.status_hz),
      "status messages per second per client, at most")(
      "max-clients", po::value<int>(&l.max_clients)->default_value(l.max_clients),
      "WebSocket clients at once")(
      "max-connections", po::value<int>(&l.max_connections)->default_value(l.max_connections),
      "open TCP connections at once")(
      "request-timeout",
      po::value<double>(&l.request_timeout_s)->default_value(l.request_timeout_s),
      "seconds an HTTP request may take to arrive")("quiet,q", "no start-up line");
  po::variables_map vm;
  if (!tools::parse_options<UsageError>(argc, argv, options, vm, help_out)) return std::nullopt;

  try {
    o.config = service::localizer_config_from(vm);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (vm.count("lcm-url")) o.config.lcm_url = vm["lcm-url"].as<std::string>();
  o.allow_remote = vm.count("allow-remote") > 0;
  o.read_only = vm.count("read-only") > 0;
  o.free_space = vm.count("no-free-space") == 0;
  o.quiet = vm.count("quiet") > 0;
  if (vm.count("height")) {
    o.slice_height = vm["height"].as<double>();
    require(std::isfinite(o.slice_height), "--height: not a finite number");
  }

  require(!o.config.map_file.empty(), "no map given (--map, or map.file in --config)");
  require(o.port >= 0 && o.port <= 65535, "--port must be in [0, 65535]");
  boost::system::error_code ec;
  boost::asio::ip::make_address(o.bind_address, ec);
  require(!ec, "--bind: '" + o.bind_address + "' is not an IP address");
  require(o.allow_remote || is_loopback_address(o.bind_address),
          "--bind " + o.bind_address +
              " can be reached from other machines: add --allow-remote (no encryption, no "
              "login: see tools/web/README.md)");
  require(o.token.size() <= 256, "--token: at most 256 characters");
  for (const char c : o.token)
    require(c > ' ' && c < 127, "--token: printable ASCII without spaces only");
  check_rate(r.estimate_hz, "--estimate-rate");
  check_rate(r.particles_hz, "--particles-rate");
  check_rate(r.depth_hz, "--depth-rate");
  check_rate(r.status_hz, "--status-rate");
  require(r.particles_max >= 1 && r.particles_max <= 100000,
          "--particles-max must be in [1, 100000]");
  require(l.max_clients >= 1 && l.max_clients <= 1000, "--max-clients must be in [1, 1000]");
  require(l.max_connections >= 1 && l.max_connections <= 10000,
          "--max-connections must be in [1, 10000]");
  require(std::isfinite(l.request_timeout_s) && l.request_timeout_s > 0.0 &&
              l.request_timeout_s <= 3600.0,
          "--request-timeout must be in (0, 3600] s");
  if (!o.log_path.empty()) {
    require(!vm.count("lcm-url"), "--log reads a file: --lcm-url does not apply");
    require(o.token.empty(),
            "--log shows a recorded run and publishes nothing: --token does not apply");
    o.read_only = true;
  }
  return o;
}

}  // namespace raymcl::web
