// The recording cache: a key from the generator, its flags and the files they name; a recording
// made once and then reused; a changed flag makes another; a failed run leaves no recording and
// says why.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "recording_cache.hpp"

using namespace raymcl::scenarios;
namespace fs = std::filesystem;

TEST(RecordingCache, FingerprintsSeeEveryByte) {
  Fingerprint a, b, c;
  a.add("ab");
  a.add("c");
  b.add("a");
  b.add("bc");
  c.add("ab");
  c.add("c");
  EXPECT_NE(a.hex(), b.hex());
  EXPECT_EQ(a.hex(), c.hex());
  EXPECT_EQ(a.hex().size(), 16u);
  const std::string file =
      (fs::temp_directory_path() / ("raymcl_fp_" + std::to_string(getpid()))).string();
  std::ofstream(file) << "one";
  const std::string before = command_key({"prog", file});
  std::ofstream(file) << "two";
  EXPECT_NE(command_key({"prog", file}), before) << "a named file's content is in the key";
  fs::remove(file);
}

TEST(RecordingCache, MakesOnceThenReuses) {
  const std::string cache =
      (fs::temp_directory_path() / ("raymcl_cache_" + std::to_string(getpid()))).string();
  const std::string sim = RAYMCL_BINARY_DIR "/bin/raymcl-sim";
  const std::string room = RAYMCL_SOURCE_DIR "/maps/room/room.ply";
  const std::vector<std::string> args{"--intrinsics", "8,6,6.5,6.5,3.5,2.5", "--frames", "5"};
  const Recording first = cached_recording(cache, "tiny", sim, room, args, {"--threads", "1"});
  ASSERT_TRUE(first.error.empty()) << first.error;
  EXPECT_FALSE(first.reused);
  for (const std::string& file : {first.log, first.gt_tum, first.info_json, first.world})
    EXPECT_TRUE(fs::is_regular_file(file)) << file;
  const auto stamp = fs::last_write_time(first.log);
  const Recording second = cached_recording(cache, "tiny", sim, room, args, {"--threads", "2"});
  EXPECT_TRUE(second.reused) << "--threads is not in the key";
  EXPECT_EQ(second.dir, first.dir);
  EXPECT_EQ(fs::last_write_time(second.log), stamp);
  std::vector<std::string> other = args;
  other.back() = "6";
  const Recording third = cached_recording(cache, "tiny", sim, room, other);
  EXPECT_FALSE(third.reused);
  EXPECT_NE(third.dir, first.dir);
  // A failure: no recording, the program's own message.
  const Recording bad = cached_recording(cache, "bad", sim, room, {"--frames", "-3"});
  EXPECT_NE(bad.error.find("--frames"), std::string::npos) << bad.error;
  EXPECT_FALSE(fs::exists(bad.dir));
  fs::remove_all(cache);
}
