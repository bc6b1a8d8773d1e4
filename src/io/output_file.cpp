#include "lvsim/io/output_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>

#include "lvsim/io/errors.hpp"

namespace lvsim {

namespace {

// The registry: fixed storage, written only outside the handler; a slot's path is complete before
// its flag is set (release store), and the handler reads flagged slots only.
constexpr int kSlots = 16;
constexpr std::size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
std::atomic<bool> g_used[kSlots];
std::atomic<unsigned> g_counter{0};

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGXFSZ};

extern "C" void unlinkTempsAndReraise(int sig) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load(std::memory_order_acquire)) ::unlink(g_paths[i]);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

int slotOf(const std::string& temp) {
  for (int i = 0; i < kSlots; ++i)
    if (g_used[i].load(std::memory_order_acquire) && temp == g_paths[i]) return i;
  return -1;
}

}  // namespace

void installTempFileCleanup() {
  static bool done = false;
  if (done) return;
  done = true;
  for (int sig : kSignals) {
    struct sigaction sa {};
    sa.sa_handler = unlinkTempsAndReraise;
    sigemptyset(&sa.sa_mask);
    for (int s : kSignals) sigaddset(&sa.sa_mask, s);  // one cleanup at a time
    ::sigaction(sig, &sa, nullptr);
  }
}

std::string newTempPath(const std::string& target) {
  if (target.empty()) throw OutputError("", "", "empty output file name");
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw OutputError(target, "", "exists and is not a regular file (refusing to replace it)");
  const std::string temp = target + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(g_counter++);
  if (temp.size() >= kPathMax) throw OutputError(target, "", "file name too long");
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i].load(std::memory_order_acquire)) continue;
    std::memcpy(g_paths[i], temp.c_str(), temp.size() + 1);
    g_used[i].store(true, std::memory_order_release);
    return temp;
  }
  throw OutputError(target, "", "too many output files open at once");
}

void releaseTempPath(const std::string& temp) {
  if (const int i = slotOf(temp); i >= 0) g_used[i].store(false, std::memory_order_release);
}

void discardTempPath(const std::string& temp) {
  ::unlink(temp.c_str());
  releaseTempPath(temp);
}

void commitTempPath(const std::string& temp, const std::string& target) {
  auto fail = [&](const std::string& what) {
    const std::string why = std::strerror(errno);
    discardTempPath(temp);
    throw OutputError(target, "", what + ": " + why);
  };
  const int fd = ::open(temp.c_str(), O_RDONLY);
  if (fd < 0) fail("cannot open " + temp);
  if (::fsync(fd) != 0) {
    ::close(fd);
    fail("cannot sync " + temp);
  }
  ::close(fd);
  struct stat st {};  // the target may have become a FIFO or device since newTempPath
  if (::stat(target.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    errno = EEXIST;
    fail("exists and is not a regular file (refusing to replace it)");
  }
  if (std::rename(temp.c_str(), target.c_str()) != 0) fail("cannot rename " + temp + " to it");
  releaseTempPath(temp);
}

AtomicTextFile::AtomicTextFile(const std::string& target) : m_target(target), m_tmp(newTempPath(target)) {
  m_out.open(m_tmp, std::ios::out | std::ios::trunc);
  if (!m_out) {
    const std::string why = std::strerror(errno);
    discardTempPath(m_tmp);
    throw OutputError(m_target, "", "cannot create temporary file " + m_tmp + ": " + why);
  }
}

AtomicTextFile::~AtomicTextFile() {
  if (m_done) return;
  m_out.close();
  discardTempPath(m_tmp);
}

void AtomicTextFile::commit() {
  m_out.flush();
  const bool ok = static_cast<bool>(m_out);
  m_out.close();
  m_done = true;
  if (!ok || m_out.fail()) {
    discardTempPath(m_tmp);
    throw OutputError(m_target, "", "write failed (disk full or file size limit?)");
  }
  commitTempPath(m_tmp, m_target);
}

}  // namespace lvsim
