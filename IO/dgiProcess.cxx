#include "dgiProcess.h"

#include "dgiInputError.h"

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <system_error>

// The system calls of signals, memory and process id: POSIX (Linux, macOS) or Windows, which
// Slicer's extension build machines also build for.
#if defined(_WIN32)
#  ifndef NOMINMAX
#    define NOMINMAX
#  endif
#  include <windows.h>
#  include <process.h>
#  include <psapi.h>
#else
#  include <unistd.h>
#  if defined(__APPLE__)
#    include <mach/mach.h>
#  endif
#endif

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
#if defined(_WIN32)
  // The C runtime's signals: Ctrl-C (SIGINT) and SIGTERM; system calls are not interrupted.
  std::signal(SIGINT, RecordSignal);
  std::signal(SIGTERM, RecordSignal);
#else
  struct sigaction action = {};
  action.sa_handler = RecordSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
#endif
}

long long
ProcessId()
{
#if defined(_WIN32)
  return static_cast<long long>(_getpid());
#else
  return static_cast<long long>(getpid());
#endif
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
#if defined(_WIN32)
  MEMORYSTATUSEX status;
  status.dwLength = sizeof(status);
  return GlobalMemoryStatusEx(&status) ? static_cast<unsigned long long>(status.ullTotalPhys) : 0;
#else
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long size = sysconf(_SC_PAGE_SIZE);
  return pages > 0 && size > 0 ? static_cast<unsigned long long>(pages) * static_cast<unsigned long long>(size) : 0;
#endif
}

unsigned long long
ResidentMemoryBytes()
{
#if defined(_WIN32)
  PROCESS_MEMORY_COUNTERS counters;
  return GetProcessMemoryInfo(GetCurrentProcess(), &counters, sizeof(counters))
           ? static_cast<unsigned long long>(counters.WorkingSetSize)
           : 0;
#elif defined(__APPLE__)
  mach_task_basic_info_data_t info;
  mach_msg_type_number_t      count = MACH_TASK_BASIC_INFO_COUNT;
  return task_info(mach_task_self(), MACH_TASK_BASIC_INFO, reinterpret_cast<task_info_t>(&info), &count) == KERN_SUCCESS
           ? static_cast<unsigned long long>(info.resident_size)
           : 0;
#else
  std::ifstream      statm("/proc/self/statm");
  unsigned long long total = 0, resident = 0;
  const long         size = sysconf(_SC_PAGE_SIZE);
  if (!(statm >> total >> resident) || size <= 0)
  {
    return 0;
  }
  return resident * static_cast<unsigned long long>(size);
#endif
}

} // namespace dgi
