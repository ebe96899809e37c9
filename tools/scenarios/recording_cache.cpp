#include "recording_cache.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "command_runner.hpp"
#include "text_format.hpp"

namespace raymcl::scenarios {

namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kFnvPrime = 1099511628211ULL;
constexpr const char* kDone = "done.txt";  // written last: its presence marks a complete folder

/// An exclusive lock on `path` (created), released on destruction.
class FileLock {
 public:
  explicit FileLock(const std::string& path) : fd_(open(path.c_str(), O_RDWR | O_CREAT, 0644)) {
    if (fd_ >= 0) flock(fd_, LOCK_EX);
  }
  ~FileLock() {
    if (fd_ >= 0) {
      flock(fd_, LOCK_UN);
      close(fd_);
    }
  }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_ = -1;
};

double read_seconds(const std::string& done) {
  std::ifstream in(done);
  double seconds = 0.0;
  in >> seconds;
  return seconds;
}

/// Makes `dir` by running `argv` (with "{dir}" replaced) into a temporary sibling folder and
/// renaming it; returns an error message or "".
std::string make_folder(const std::string& dir, std::vector<std::string> argv, double& seconds) {
  const std::string tmp = dir + ".tmp" + std::to_string(getpid());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return tmp + ": cannot create: " + ec.message();
  for (std::string& a : argv) {
    const auto at = a.find("{dir}");
    if (at != std::string::npos) a.replace(at, 5, tmp);
  }
  const CommandResult r = run_command(argv, tmp + "/output.txt");
  seconds = r.seconds;
  if (r.exit_code != 0) {
    const std::string why = last_line_with(tmp + "/output.txt", ": ");
    const std::string kept = dir + ".failed";
    fs::remove_all(kept, ec);
    fs::rename(tmp, kept, ec);
    return tools::format("%s exited with %d: %s (output in %s)", argv[0].c_str(), r.exit_code,
                         why.c_str(), kept.c_str());
  }
  std::ofstream(tmp + "/" + kDone) << tools::format("%.3f", seconds) << "\n";
  fs::rename(tmp, dir, ec);
  if (ec) {
    fs::remove_all(tmp, ec);  // Another suite finished it first.
  }
  return "";
}

}  // namespace

void Fingerprint::add(std::string_view bytes) {
  for (const unsigned char c : bytes) hash_ = (hash_ ^ c) * kFnvPrime;
  // A separator, so that ("ab", "c") and ("a", "bc") differ.
  hash_ = (hash_ ^ 0xffu) * kFnvPrime;
}

void Fingerprint::add_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::string buffer(1 << 20, '\0');
  while (in.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || in.gcount() > 0)
    add(std::string_view(buffer.data(), static_cast<std::size_t>(in.gcount())));
}

std::string Fingerprint::hex() const {
  return tools::format("%016llx", static_cast<unsigned long long>(hash_));
}

std::string command_key(const std::vector<std::string>& argv) {
  Fingerprint f;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    f.add(argv[i]);
    std::error_code ec;
    if (fs::is_regular_file(argv[i], ec)) f.add_file(argv[i]);
  }
  return f.hex();
}

Recording cached_recording(const std::string& cache_dir, const std::string& name,
                           const std::string& sim_binary, const std::string& world,
                           const std::vector<std::string>& args,
                           const std::vector<std::string>& run_args) {
  std::vector<std::string> argv{sim_binary, "--map", world};
  argv.insert(argv.end(), args.begin(), args.end());
  Recording r;
  r.dir = cache_dir + "/" + name + "-" + command_key(argv);
  r.log = r.dir + "/sim.lcm";
  r.gt_tum = r.dir + "/gt.tum";
  r.info_json = r.dir + "/info.json";
  r.world = r.dir + "/world.ply";
  std::error_code ec;
  fs::create_directories(cache_dir, ec);
  const FileLock lock(r.dir + ".lock");
  if (fs::exists(r.dir + "/" + kDone)) {
    r.reused = true;
    r.generate_seconds = read_seconds(r.dir + "/" + kDone);
    return r;
  }
  argv.insert(argv.end(), run_args.begin(), run_args.end());
  argv.insert(argv.end(), {"--out-log", "{dir}/sim.lcm", "--gt-tum", "{dir}/gt.tum", "--info-json",
                           "{dir}/info.json", "--world-out", "{dir}/world.ply", "--quiet"});
  r.error = make_folder(r.dir, argv, r.generate_seconds);
  return r;
}

std::string cached_product(const std::string& cache_dir, const std::string& name,
                           const std::vector<std::string>& argv, const std::string& file,
                           std::string& error, double& seconds) {
  const std::string dir = cache_dir + "/" + name + "-" + command_key(argv);
  std::error_code ec;
  fs::create_directories(cache_dir, ec);
  const FileLock lock(dir + ".lock");
  error.clear();
  if (fs::exists(dir + "/" + kDone)) {
    seconds = read_seconds(dir + "/" + kDone);
    return dir + "/" + file;
  }
  error = make_folder(dir, argv, seconds);
  return error.empty() ? dir + "/" + file : "";
}

}  // namespace raymcl::scenarios
