#include "dgiProcess.h"

#include "dgiInputError.h"

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <system_error>

#include <unistd.h>

namespace fs = std::filesystem;

namespace dgi
{

namespace
{
std::atomic<int> s_Signal{ 0 };
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs a lock-free atomic");
std::vector<std::string> s_Committed;
std::mutex               s_CommittedMutex;
bool                     s_TrackCommitted = false;

extern "C" void
RecordSignal(int signal)
{
  s_Signal.store(signal);
}
} // namespace

void
InstallInterruptHandlers()
{
  struct sigaction action = {};
  action.sa_handler = RecordSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int
InterruptSignal()
{
  return s_Signal.load();
}

void
ThrowIfInterrupted()
{
  if (const int signal = s_Signal.load())
  {
    throw Interrupted(signal);
  }
}

void
TrackCommittedFiles()
{
  std::lock_guard<std::mutex> lock(s_CommittedMutex);
  s_TrackCommitted = true;
}

void
RecordCommittedFile(const std::string & path)
{
  std::lock_guard<std::mutex> lock(s_CommittedMutex);
  if (s_TrackCommitted)
  {
    s_Committed.push_back(path);
  }
}

std::vector<std::string>
CommittedFiles()
{
  std::lock_guard<std::mutex> lock(s_CommittedMutex);
  return s_Committed;
}

void
RemoveCommittedFiles()
{
  std::lock_guard<std::mutex> lock(s_CommittedMutex);
  for (const auto & file : s_Committed)
  {
    std::error_code ec;
    fs::remove(file, ec);
  }
  s_Committed.clear();
}

unsigned long long
PhysicalMemoryBytes()
{
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<unsigned long long>(pages) * static_cast<unsigned long long>(size) : 0;
}

unsigned long long
ResidentMemoryBytes()
{
  std::ifstream      statm("/proc/self/statm");
  unsigned long long total = 0, resident = 0;
  const long         size = sysconf(_SC_PAGE_SIZE);
  if (!(statm >> total >> resident) || size <= 0)
  {
    return 0;
  }
  return resident * static_cast<unsigned long long>(size);
}

} // namespace dgi
