#include "output_dir.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>

namespace adrcsm::report {
namespace {

namespace fs = std::filesystem;

std::string reason(int err) { return err != 0 ? std::strerror(err) : "unknown error"; }

// A path without a trailing separator, absolute, with "." and ".." resolved lexically.
fs::path normal_absolute(const fs::path& p) {
  fs::path out = fs::absolute(p).lexically_normal();
  if (out.filename().empty()) out = out.parent_path();
  return out;
}

// The folder `p` (normal and absolute) names: a symlink followed to its target, as often as
// the target is a link again (up to 40, the kernel's limit), made or not. Publishing then
// renames into the target and keeps the link; renaming onto the link would replace it.
fs::path follow_links(fs::path p, const fs::path& asked) {
  for (int hops = 0; hops < 40; ++hops) {
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec)) || ec) return p;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) throw std::runtime_error("output path '" + asked.string() + "': " + ec.message());
    p = normal_absolute(target.is_absolute() ? target : p.parent_path() / target);
  }
  throw std::runtime_error("output path '" + asked.string() +
                           "': too many levels of symbolic links");
}

// The pid in ".<name>.<kind>-<pid>-<n>", or 0 when `entry` is not such a name.
pid_t pid_of(const std::string& entry, const std::string& name, const char* kind) {
  const std::string prefix = "." + name + "." + kind + "-";
  if (!entry.starts_with(prefix)) return 0;
  const std::string rest = entry.substr(prefix.size());
  const std::size_t dash = rest.find('-');
  if (dash == 0 || dash == std::string::npos) return 0;
  pid_t pid = 0;
  for (std::size_t i = 0; i < dash; ++i) {
    if (rest[i] < '0' || rest[i] > '9' || pid > 100000000) return 0;
    pid = pid * 10 + (rest[i] - '0');
  }
  return pid;
}

// Removes the staging and old folders of `name` in `parent` whose process is gone.
void remove_stale(const fs::path& parent, const std::string& name) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string entry = e.path().filename().string();
    for (const char* kind : {"staging", "old"}) {
      const pid_t pid = pid_of(entry, name, kind);
      if (pid <= 0 || pid == ::getpid()) continue;
      if (::kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
      std::error_code rm;
      fs::remove_all(e.path(), rm);
    }
  }
}

// The staging folders of this process that are not published or removed yet: what a signal
// removes (remove_staging_on_signals). Never destroyed: a signal may come while static
// objects are destroyed after main() returns, and the watching thread still uses them.
std::mutex& staging_mutex() {
  static auto* m = new std::mutex;
  return *m;
}
std::set<fs::path>& live_staging() {
  static auto* folders = new std::set<fs::path>;
  return *folders;
}
// While publish() has moved the old run aside (no exchange on the file system) and not yet
// put the new one in its place: {old, final}, which a signal renames back.
std::pair<fs::path, fs::path>& moved_aside() {
  static auto* pair = new std::pair<fs::path, fs::path>;
  return *pair;
}
void forget_staging(const fs::path& p) {
  const std::lock_guard lock(staging_mutex());
  live_staging().erase(p);
}

fs::path sibling(const fs::path& final_path, const char* kind) {
  static std::atomic<unsigned> counter{0};
  return final_path.parent_path() / ("." + final_path.filename().string() + "." + kind + "-" +
                                     std::to_string(::getpid()) + "-" + std::to_string(++counter));
}

}  // namespace

OutputDir::OutputDir(const fs::path& final_dir)
    : final_(follow_links(normal_absolute(final_dir), final_dir)) {
  if (final_.filename().empty() || final_ == final_.root_path())
    throw std::runtime_error("cannot write outputs to '" + final_dir.string() +
                             "': name a folder below it");
  std::error_code ec;
  const auto st = fs::status(final_, ec);
  if (fs::exists(st)) {
    if (!fs::is_directory(st))
      throw std::runtime_error("output path '" + final_dir.string() +
                               "' exists and is not a folder");
    const bool marked = fs::exists(final_ / kMarker, ec);
    if (!marked && !fs::is_empty(final_, ec))
      throw std::runtime_error("output folder '" + final_dir.string() +
                               "' holds files adrcsm did not write (it has no " + kMarker +
                               " file); name a new or empty folder, or remove this one");
  }
  const fs::path parent = final_.parent_path();
  fs::create_directories(parent, ec);
  if (ec)
    throw std::runtime_error("cannot create folder '" + parent.string() + "': " + ec.message());
  remove_stale(parent, final_.filename().string());
  staging_ = sibling(final_, "staging");
  {
    const std::lock_guard lock(staging_mutex());
    if (!fs::create_directory(staging_, ec) || ec)
      throw std::runtime_error("cannot create folder '" + final_.string() +
                               "' (its staging folder '" + staging_.string() +
                               "'): " + (ec ? ec.message() : "it exists"));
    live_staging().insert(staging_);
  }
}

OutputDir::~OutputDir() {
  if (published_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
  forget_staging(staging_);
}

void OutputDir::publish() {
  {
    OutputFile marker(staging_ / kMarker);
    marker.stream() << "adrcsm output: the next run into this folder replaces it whole\n";
    marker.commit();
  }
  std::error_code ec;
  if (!fs::exists(final_, ec)) {
    fs::rename(staging_, final_, ec);
    if (ec)
      throw std::runtime_error("cannot move outputs into '" + final_.string() +
                               "': " + ec.message());
    published_ = true;
    forget_staging(staging_);
    return;
  }
  // The final folder exists: exchange the two in one step, then delete the old run.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) != 0) {
    const int err = errno;
    if (err != EINVAL && err != ENOSYS && err != ENOTSUP)
      throw std::runtime_error("cannot replace '" + final_.string() + "': " + reason(err));
    // No exchange on this file system: move the old run aside first.
    const fs::path old = sibling(final_, "old");
    {
      const std::lock_guard lock(staging_mutex());
      moved_aside() = {old, final_};
    }
    fs::rename(final_, old, ec);
    if (ec) {
      const std::lock_guard lock(staging_mutex());
      moved_aside() = {};
      throw std::runtime_error("cannot replace '" + final_.string() + "': " + ec.message());
    }
    fs::rename(staging_, final_, ec);
    {
      const std::lock_guard lock(staging_mutex());
      moved_aside() = {};
    }
    if (ec) {
      std::error_code back;
      fs::rename(old, final_, back);
      throw std::runtime_error("cannot move outputs into '" + final_.string() +
                               "': " + ec.message());
    }
    forget_staging(staging_);
    staging_ = old;
  }
  published_ = true;
  fs::remove_all(staging_, ec);  // now the old run; a leftover is removed as stale next time
  forget_staging(staging_);
}

void remove_staging_on_signals() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t watched;
    sigemptyset(&watched);
    for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction now {};
      if (::sigaction(sig, nullptr, &now) == 0 && now.sa_handler == SIG_DFL)
        sigaddset(&watched, sig);  // an ignored signal stays ignored (nohup, a shell's &)
    }
    ::pthread_sigmask(SIG_BLOCK, &watched, nullptr);
    std::thread([watched] {
      int sig = 0;
      while (::sigwait(&watched, &sig) != 0) {
      }
      {
        const std::lock_guard lock(staging_mutex());  // no new staging folder from here on
        // Best effort: a thread still writing into a folder may leave some of it, which the
        // next run into the same place removes as stale.
        for (const auto& folder : live_staging()) {
          std::error_code ec;
          fs::remove_all(folder, ec);
        }
        // The old run moved aside by a publish() that had not put the new one in place.
        if (const auto& [old, final_dir] = moved_aside(); !old.empty()) {
          std::error_code ec;
          if (!fs::exists(final_dir, ec)) fs::rename(old, final_dir, ec);
        }
        // The process ends as the signal would have ended it.
        ::signal(sig, SIG_DFL);
        sigset_t one;
        sigemptyset(&one);
        sigaddset(&one, sig);
        ::pthread_sigmask(SIG_UNBLOCK, &one, nullptr);
        ::raise(sig);
      }
    }).detach();
  });
}

fs::path user_path(const fs::path& path) {
  fs::path out;
  for (const auto& part : path) {
    const std::string name = part.string();
    const std::size_t at = name.rfind(".staging-");
    if (name.size() > 1 && name[0] == '.' && at != std::string::npos && at > 1) {
      const std::string folder = name.substr(1, at - 1);
      if (pid_of(name, folder, "staging") > 0) {
        out /= folder;
        continue;
      }
    }
    out /= part;
  }
  return out;
}

OutputFile::OutputFile(fs::path path) : path_(std::move(path)), out_(nullptr) {
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot write '" + user_path(path_).string() + "': " + reason(errno));
  buffer_ = std::make_unique<Buffer>(fd);
  out_.rdbuf(buffer_.get());
}

OutputFile::~OutputFile() {
  if (committed_) return;
  buffer_->close();
  std::error_code ec;
  if (fs::is_regular_file(fs::symlink_status(path_, ec))) fs::remove(path_, ec);  // never a device
}

void OutputFile::commit() {
  out_.flush();
  if (!buffer_->close() || !out_)
    throw std::runtime_error("error writing '" + user_path(path_).string() +
                             "': " + reason(buffer_->error()));
  committed_ = true;
}

std::string OutputFile::write_error() const {
  if (buffer_->error() == 0 && out_) return "";
  return "error writing '" + user_path(path_).string() + "': " + reason(buffer_->error());
}

bool OutputFile::Buffer::drain() {
  for (const char* p = pbase(); p < pptr();) {
    const ssize_t n = ::write(fd_, p, static_cast<std::size_t>(pptr() - p));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (error_ == 0) error_ = n < 0 ? errno : EIO;
      setp(data_, data_ + sizeof data_);  // drop what cannot be written
      return false;
    }
    p += n;
  }
  setp(data_, data_ + sizeof data_);
  return error_ == 0;
}

OutputFile::Buffer::int_type OutputFile::Buffer::overflow(int_type c) {
  if (!drain()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

bool OutputFile::Buffer::close() {
  if (fd_ < 0) return error_ == 0;
  drain();
  if (::close(fd_) != 0 && error_ == 0) error_ = errno;
  fd_ = -1;
  return error_ == 0;
}

}  // namespace adrcsm::report
