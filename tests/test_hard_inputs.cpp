// Inputs that are not what they claim: a FIFO or a device where a file belongs (reading one
// would block or never end), two bakes into one folder at once.
#include <filesystem>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atmolut/error.h>
#include <atmolut/exr.h>
#include <atmolut/params.h>

namespace atmolut {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("atmolut_hard_" + std::to_string(::getpid()) + "_" + name);
}

void expect_error_with(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(HardInputs, AFifoOrADeviceIsRefusedNotRead) {
  const fs::path fifo = scratch("fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string f = fifo.string();
  expect_error_with([&] { load_params_file(f); }, "FIFO, device or socket");
  expect_error_with([&] { read_lut_file_info(f); }, "FIFO, device or socket");
  expect_error_with([&] { read_optical_depth_exr(f, preset("earth")); }, "FIFO, device or socket");
  expect_error_with([&] { describe_baked(f); }, "FIFO, device or socket");
  // A set whose manifest is a FIFO.
  const fs::path set = scratch("set");
  fs::create_directories(set);
  ASSERT_EQ(::mkfifo((set / kManifestFile).c_str(), 0600), 0);
  expect_error_with([&] { load_lut_set(set.string()); }, "FIFO, device or socket");
  if (fs::exists("/dev/zero")) expect_error_with([&] { load_params_file("/dev/zero"); }, "FIFO, device or socket");
  expect_error_with([&] { load_params_file(scratch("missing").string()); }, "not found");
  fs::remove(fifo);
  fs::remove_all(set);
}

TEST(HardInputs, ASecondBakeIntoALockedFolderFailsAtOnce) {
  const fs::path dir = scratch("locked");
  {
    const LutSetFolderLock first(dir.string());
    EXPECT_TRUE(fs::is_directory(dir));
    expect_error_with([&] { LutSetFolderLock second(dir.string()); }, "another bake is writing this folder");
  }
  // Released with the first lock's end (and by the kernel when a process dies).
  EXPECT_NO_THROW(LutSetFolderLock again(dir.string()));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace atmolut
