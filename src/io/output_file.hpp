#pragma once
// Every output file is built under a unique temporary name next to the target and renamed onto it
// only when complete, so the requested name holds either the previous file or the whole new one.
// Temporary names are registered in a small signal-safe table: SIGINT, SIGTERM, SIGHUP and SIGXFSZ
// (ulimit -f) unlink them, then the signal is re-raised with its default action.
#include <cstdint>
#include <fstream>
#include <string>

namespace lvsim {

// Installs the handlers (idempotent; called by the command line before any output is opened).
void installTempFileCleanup();

// A fresh temporary name for `target`: "<target>.tmp.<pid>.<n>" (n counts per process), registered
// for cleanup. Throws OutputError when the target exists and is not a regular file (/dev/null,
// a FIFO, a directory: a rename would replace or fail on it) or when the table is full.
std::string newTempPath(const std::string& target);
// Forgets a registered temporary name (after its rename, or after removing it).
void releaseTempPath(const std::string& temp);
// Removes the temporary file and forgets its name.
void discardTempPath(const std::string& temp);
// fsync(temp), then rename(temp, target); releases the name. Throws OutputError (the temporary
// file is then removed).
void commitTempPath(const std::string& temp, const std::string& target);

// A text output (CSV, listing) through a temporary file: write to stream(), then commit(). Without
// commit() the temporary file is removed and the target is untouched.
class AtomicTextFile {
 public:
  explicit AtomicTextFile(const std::string& target);
  ~AtomicTextFile();
  AtomicTextFile(const AtomicTextFile&) = delete;
  AtomicTextFile& operator=(const AtomicTextFile&) = delete;
  std::ostream& stream() { return m_out; }
  // Flushes and checks the stream (a full disk shows here), then commitTempPath.
  void commit();

 private:
  std::string m_target, m_tmp;
  std::ofstream m_out;
  bool m_done = false;
};

}  // namespace lvsim
