// adrcsm outputs: a folder written whole or not at all, and files that name their errors.
#pragma once

#include <filesystem>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>

namespace adrcsm::report {

/// An output folder that is replaced whole, never mixed.
///
/// Everything is written into a fresh staging folder beside the final one,
/// `<parent>/.<name>.staging-<pid>-<n>` (path()). publish() marks it (kMarker) and puts it in
/// place of the final folder with one rename: when the final folder exists, the two are
/// exchanged atomically (renameat2 RENAME_EXCHANGE; where the file system cannot, the old
/// folder is first renamed to `.<name>.old-<pid>-<n>`) and the old contents are deleted. So
/// the final folder always holds one complete run: a run that is killed leaves it as the last
/// complete run left it, plus a staging folder that the next run into the same place removes
/// (a staging or old folder whose process is gone is stale). Files of controllers a scenario
/// no longer has go with the old folder.
///
/// A final folder that exists must be empty or carry the marker: adrcsm never replaces a
/// folder it did not write. A final path that is a symbolic link names its target (followed
/// through links to links): the outputs go there and the link stays.
class OutputDir {
 public:
  /// The file that marks a folder as adrcsm's output.
  static constexpr const char* kMarker = ".adrcsm-output";

  /// Throws std::runtime_error naming the folder when final_dir exists and is not a folder,
  /// or is a non-empty folder without the marker, or when the staging folder cannot be made.
  explicit OutputDir(const std::filesystem::path& final_dir);
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;

  /// Where the outputs are written until publish().
  const std::filesystem::path& path() const { return staging_; }
  /// Where they appear after publish().
  const std::filesystem::path& final_path() const { return final_; }
  /// Puts the staging folder in place of the final one; throws std::runtime_error with
  /// the reason on failure (the final folder is then as it was).
  void publish();

 private:
  std::filesystem::path final_, staging_;
  bool published_ = false;
};

/// Makes SIGINT, SIGTERM and SIGHUP (those not ignored when it is called) remove every
/// staging folder of this process (best effort: what a thread writes meanwhile may stay, and
/// is stale for the next run) and put back an old run that publish() had moved aside,
/// before the process ends by the signal as it would have
/// (exit status 128 + N from a shell). The signals are blocked in the calling thread, and so
/// in every thread it starts later, and taken by one watching thread: call it first in
/// main(), before any thread. For the command, not for a library in a host process (Python,
/// Octave) whose signals are its own.
void remove_staging_on_signals();

/// `path` as the user named it: a part that is a staging folder of OutputDir
/// (".NAME.staging-PID-N") is shown as NAME, so that an error while writing names the
/// output folder the user asked for, not the staging folder that exists only meanwhile.
std::filesystem::path user_path(const std::filesystem::path& path);

/// A file opened for writing at its final path. commit() flushes and closes it and throws
/// std::runtime_error naming the file (as user_path shows it) and the reason on any write error;
/// destroyed without commit() (an exception while writing), it removes the partial file.
/// Whole-or-nothing for a run's folder comes from OutputDir.
class OutputFile {
 public:
  explicit OutputFile(std::filesystem::path path);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  std::ostream& stream() { return out_; }
  void commit();
  /// A write has failed (out of space, say): the error commit() would throw, "" while none.
  /// A long writer checks it as it goes, so that it stops early, not after all its work.
  std::string write_error() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  // A buffer over a file descriptor that keeps the errno of its first failed write.
  class Buffer : public std::streambuf {
   public:
    explicit Buffer(int fd) : fd_(fd) { setp(data_, data_ + sizeof data_); }
    int error() const { return error_; }
    /// Writes what is buffered and closes; false on any error (error() says which).
    bool close();

   protected:
    int_type overflow(int_type c) override;
    int sync() override { return drain() ? 0 : -1; }

   private:
    bool drain();
    int fd_;
    int error_ = 0;
    char data_[1 << 16];
  };

  std::filesystem::path path_;
  std::unique_ptr<Buffer> buffer_;
  std::ostream out_;
  bool committed_ = false;
};

}  // namespace adrcsm::report
