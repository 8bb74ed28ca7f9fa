#include "io/run_dir.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

namespace sandflow::io {

namespace fs = std::filesystem;

namespace {
const char* const layout[] = {"config.toml", "log.txt", "diagnostics.csv", "snapshots",
                              "checkpoints"};

// The step of "checkpoint_<digits>.bin", or -1 for any other name (temporaries included).
long checkpoint_step(const std::string& file) {
  const std::string prefix = "checkpoint_", suffix = ".bin";
  if (file.size() <= prefix.size() + suffix.size() || file.rfind(prefix, 0) != 0 ||
      file.compare(file.size() - suffix.size(), suffix.size(), suffix) != 0)
    return -1;
  const std::string digits =
      file.substr(prefix.size(), file.size() - prefix.size() - suffix.size());
  if (digits.size() > 18 ||
      !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
    return -1;
  return std::stol(digits);
}

// ".NAME.tmp.PID": the temporary name under which AtomicPath writes NAME. When a run starts,
// any such file belongs to a process that died before renaming it.
bool is_stale_temporary(const std::string& file) {
  const auto tmp = file.rfind(".tmp.");
  if (file.size() < 2 || file[0] != '.' || tmp == std::string::npos || tmp == 0) return false;
  const std::string pid = file.substr(tmp + 5);
  return !pid.empty() && pid != std::to_string(::getpid()) &&
         std::all_of(pid.begin(), pid.end(), [](unsigned char c) { return std::isdigit(c); });
}
}  // namespace

RunDir::RunDir(fs::path root) : root_(std::move(root)) {}

void RunDir::make_layout() const {
  std::error_code ec;
  for (const auto& d : {root_, snapshot_dir(), checkpoint_dir()}) {
    fs::create_directories(d, ec);
    if (ec) throw InputError(fmt::format("cannot create {}: {}", d.string(), ec.message()));
  }
}

RunDir RunDir::create(const fs::path& root, bool overwrite) {
  RunDir r(root);
  std::error_code ec;
  if (fs::exists(root, ec)) {
    if (!fs::is_directory(root, ec))
      throw InputError(fmt::format("run directory {} exists and is not a directory",
                                   root.string()));
    if (!fs::is_empty(root, ec)) {
      if (!overwrite)
        throw InputError(fmt::format(
            "run directory {} exists and is not empty; choose another, restart from it, or "
            "ask to overwrite it",
            root.string()));
      for (const char* entry : layout) {
        fs::remove_all(root / entry, ec);
        if (ec)
          throw InputError(fmt::format("cannot remove {}: {}", (root / entry).string(),
                                       ec.message()));
      }
      log::info("overwriting run directory {}", root.string());
    }
  }
  r.make_layout();
  return r;
}

RunDir RunDir::open(const fs::path& root) {
  std::error_code ec;
  if (!fs::is_directory(root, ec))
    throw InputError(fmt::format("run directory {} does not exist", root.string()));
  RunDir r(root);
  r.make_layout();
  for (const auto& d : {r.root_, r.snapshot_dir(), r.checkpoint_dir()})
    for (const auto& f : fs::directory_iterator(d)) {
      const std::string name = f.path().filename().string();
      if (!f.is_regular_file() || !is_stale_temporary(name)) continue;
      fs::remove(f.path(), ec);
      log::info("removed {} (left by an interrupted write)", f.path().string());
    }
  return r;
}

fs::path RunDir::checkpoint_file(long step) const {
  if (step < 0) throw RunError(fmt::format("checkpoint step {} < 0", step));
  return checkpoint_dir() / fmt::format("checkpoint_{:09d}.bin", step);
}

void RunDir::write_config(const std::string& resolved_toml) const {
  write_file_atomic(config_file(), resolved_toml);
}

std::vector<std::pair<long, fs::path>> RunDir::checkpoints() const {
  std::vector<std::pair<long, fs::path>> out;
  std::error_code ec;
  if (!fs::is_directory(checkpoint_dir(), ec)) return out;
  for (const auto& f : fs::directory_iterator(checkpoint_dir())) {
    const long step = checkpoint_step(f.path().filename().string());
    if (step >= 0 && f.is_regular_file()) out.emplace_back(step, f.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::optional<CheckpointReader> RunDir::newest_checkpoint() const {
  const auto all = checkpoints();
  for (auto it = all.rbegin(); it != all.rend(); ++it) {
    try {
      return CheckpointReader(it->second);
    } catch (const std::exception& e) {
      log::warn("skipping checkpoint {}: {}", it->second.string(), e.what());
    }
  }
  return std::nullopt;
}

void RunDir::prune_checkpoints(std::size_t keep) const {
  if (keep < 1) throw RunError("prune_checkpoints: keep at least one checkpoint");
  const auto all = checkpoints();
  if (all.size() <= keep) return;
  for (std::size_t k = 0; k + keep < all.size(); ++k) {
    std::error_code ec;
    fs::remove(all[k].second, ec);
    if (ec) log::warn("cannot remove {}: {}", all[k].second.string(), ec.message());
  }
}

}  // namespace sandflow::io
