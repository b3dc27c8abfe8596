// Staging: every file is written under a temporary name in its folder and renamed onto its own
// name only when whole, so an interrupted bake never leaves a file that loads and never harms an
// older good one. write_lut_set renames a set's files only when all of them are written.
#include <algorithm>
#include <atomic>
#include <fstream>
#include <optional>
#include <system_error>

#include "atmolut/error.h"
#include "exr_internal.h"

#if defined(_WIN32)
#include <process.h>
#else
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#endif

namespace atmolut {

namespace exr_detail {

namespace {

long process_id() {
#if defined(_WIN32)
  return static_cast<long>(_getpid());
#else
  return static_cast<long>(::getpid());
#endif
}

// A name next to `final_path` that no other writer (process or thread) uses.
fs::path temporary_name(const fs::path& final_path) {
  static std::atomic<unsigned> counter{0};
  const unsigned n = counter.fetch_add(1);
  std::string suffix = ".tmp-" + std::to_string(process_id());
  // Appended piecewise: GCC 12 at -O3 warns wrongly (-Wrestrict) about "-" + std::to_string(n) here.
  if (n) {
    suffix += '-';
    suffix += std::to_string(n);
  }
  fs::path tmp = final_path;
  tmp += suffix;
  return tmp;
}

// Flushes a file (or folder) to disk so that a rename never publishes a file whose data is not
// there yet. Best effort: failures to open are ignored, failures to sync are reported.
void sync_path(const fs::path& path, bool must_succeed) {
#if defined(_WIN32)
  (void)path;
  (void)must_succeed;
#else
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0 && must_succeed) fail(path.string(), "cannot flush to disk");
#endif
}

void write_text_to(const fs::path& file, const std::string& text) {
  std::ofstream os(file, std::ios::binary | std::ios::trunc);
  if (!os) fail(file.string(), "cannot create");
  os.write(text.data(), static_cast<std::streamsize>(text.size()));
  os.flush();
  os.close();
  if (os.fail()) fail(file.string(), "write failed (disk full?)");
}

}  // namespace

StagedFile::StagedFile(fs::path final_path) : final_(std::move(final_path)), tmp_(temporary_name(final_)) {}

StagedFile::~StagedFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void StagedFile::check_target() const {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(final_, ec);
  if (fs::exists(st) && fs::is_directory(st))
    fail(final_.string(), "cannot replace: it is a folder");
}

void StagedFile::commit() {
  sync_path(tmp_, true);
  std::error_code ec;
  fs::rename(tmp_, final_, ec);
  if (ec) fail(final_.string(), "cannot rename " + tmp_.filename().string() + " onto it: " + ec.message());
  committed_ = true;
}

void write_staged(const std::string& path, const std::function<void(const fs::path& tmp)>& write) {
  try {
    StagedFile staged{fs::path(path)};
    staged.check_target();
    write(staged.tmp());
    staged.commit();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(path, "cannot write: " + describe_exception(e));
  }
}

namespace {

// The in-scatter tables, checked and prepared (float16: scaled and rounded) before anything
// is written.
PreparedTables prepare_tables(const LutSet& luts, const fs::path& folder) {
  const AtmosphereParams& params = luts.params();
  PreparedTables tables;
  if (luts.scattering()) {
    check_scattering_matches(*luts.scattering(), params, (folder / kScatteringFile).string());
    tables.push_back(std::make_unique<PreparedTable>());
    prepare_scattering(*tables.back(), *luts.scattering(), params);
  }
  if (luts.multiple()) {
    check_scattering_matches(*luts.multiple(), params, (folder / kMultipleFile).string(), kKindMultiple);
    tables.push_back(std::make_unique<PreparedTable>());
    prepare_scattering(*tables.back(), *luts.multiple(), params, kKindMultiple);
  }
  const std::pair<const std::optional<SunAngleTable>*, SunAngleTableKind> sun_tables[] = {
      {&luts.irradiance(), SunAngleTableKind::sky_irradiance},
      {&luts.multiple_transfer(), SunAngleTableKind::multiple_transfer}};
  for (const auto& [table, kind] : sun_tables) {
    if (!*table) continue;
    const std::string path = (folder / table_file(kind)).string();
    if ((*table)->kind() != kind)
      fail(path, std::string("refusing to write a \"") + table_kind_name((*table)->kind()) + "\" table as the \"" +
                     table_kind_name(kind) + "\" table of the set");
    check_sun_angle_matches(**table, params, path);
    tables.push_back(std::make_unique<PreparedTable>());
    prepare_sun_angle(*tables.back(), **table, params);
  }
  return tables;
}

}  // namespace

}  // namespace exr_detail

using namespace exr_detail;

void check_lut_set_folder(const std::string& dir) {
  if (dir.empty()) throw Error("--out: a folder is needed");
  std::error_code ec;
  fs::path p = fs::absolute(fs::path(dir), ec);
  if (ec) fail(dir, "not a usable path: " + ec.message());
  // The folder itself, or the nearest ancestor that exists.
  while (!fs::exists(fs::symlink_status(p, ec)) && p.has_parent_path() && p.parent_path() != p) p = p.parent_path();
  if (!fs::is_directory(p, ec)) fail(dir, p.string() == fs::absolute(fs::path(dir), ec).string()
                                              ? "exists and is not a folder"
                                              : p.string() + " is not a folder: the set's folder cannot be created");
#ifndef _WIN32
  if (access(p.c_str(), W_OK | X_OK) != 0) fail(dir, p.string() + " is not writable");
#endif
}

LutSetFolderLock::LutSetFolderLock(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(fs::path(dir), ec);
  if (!fs::is_directory(fs::path(dir), ec)) fail(dir, "cannot create the folder" + (ec ? ": " + ec.message() : ""));
#ifndef _WIN32
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) fail(dir, "cannot open the folder to lock it");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    fail(dir, "another bake is writing this folder now (its lock is held); wait for it or bake elsewhere");
  }
#endif
}

LutSetFolderLock::~LutSetFolderLock() {
#ifndef _WIN32
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the lock
#endif
}

void write_lut_set(const LutSet& luts, const std::string& dir, const BakeReport& report) {
  const AtmosphereParams& params = luts.params();
  const OpticalDepthLut& lut = luts.optical_depth();
  const fs::path folder(dir);
  const fs::path exr_path = folder / kOpticalDepthFile;
  check_lut_matches(lut, params, exr_path.string());
  const PreparedTables tables = prepare_tables(luts, folder);

  try {
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder)) fail(dir, "cannot create the folder" + (ec ? ": " + ec.message() : ""));
    // Everything is written under temporary names first and renamed only when all of it is
    // whole, the manifest last: a failure before the renames leaves an older set untouched.
    StagedFile exr{exr_path};
    std::vector<std::unique_ptr<StagedFile>> staged;
    for (const auto& t : tables) staged.push_back(std::make_unique<StagedFile>(folder / t->file));
    StagedFile man{folder / kManifestFile};
    exr.check_target();
    for (const auto& s : staged) s->check_target();
    man.check_target();
    write_exr_to(exr.tmp(), lut, params);
    for (size_t i = 0; i < tables.size(); ++i) write_image_to(staged[i]->tmp(), tables[i]->image, params);

    // The manifest lists each file's size on disk.
    const std::uintmax_t od_disk_bytes = fs::file_size(exr.tmp());
    std::vector<std::uintmax_t> table_disk_bytes;
    for (const auto& s : staged) table_disk_bytes.push_back(fs::file_size(s->tmp()));
    write_text_to(man.tmp(), manifest_text(luts, report, tables, od_disk_bytes, table_disk_bytes));

    exr.commit();
    for (const auto& s : staged) s->commit();
    man.commit();
    // Tables of an earlier bake that this set lacks: the manifest no longer lists them.
    for (const char* name : {kScatteringFile, kMultipleFile, kIrradianceFile, kMultipleTransferFile}) {
      if (std::any_of(tables.begin(), tables.end(), [&](const auto& t) { return t->file == name; })) continue;
      const fs::path stale = folder / name;
      if (fs::is_regular_file(fs::symlink_status(stale, ec))) fs::remove(stale, ec);
    }
    sync_path(folder, false);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    fail(dir, "cannot write the LUT set: " + describe_exception(e));
  }
}

}  // namespace atmolut
