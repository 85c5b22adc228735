// What a tool's process provides to a run: interruption by SIGINT and SIGTERM, the list of
// output files to remove when a run fails, and the machine's and the process's memory.
#ifndef dgiProcess_h
#define dgiProcess_h

#include <string>
#include <vector>

namespace dgi
{

/** Installs handlers for SIGINT and SIGTERM that only record the signal (an atomic store); the
 * work checks it: ThrowIfInterrupted, or a filter's progress observer aborting the filter. */
void
InstallInterruptHandlers();

/** The signal received since InstallInterruptHandlers, or 0. */
int
InterruptSignal();

/** Throws Interrupted when a signal has arrived. */
void
ThrowIfInterrupted();

/** From now on, remembers the files WriteAtomically moves into place (a tool's outputs). */
void
TrackCommittedFiles();

/** Records a file moved into place (WriteAtomically calls it), when tracking is on. */
void
RecordCommittedFile(const std::string & path);

/** The files WriteAtomically has moved into place since TrackCommittedFiles (to remove them
 * when the run fails after writing some of its outputs). */
std::vector<std::string>
CommittedFiles();

/** Removes the files of CommittedFiles (a failed run leaves none of its outputs). */
void
RemoveCommittedFiles();

/** This process's id (for unique temporary names). */
long long
ProcessId();

/** Physical memory of the machine in bytes (sysconf; Windows: GlobalMemoryStatusEx), 0 if
 * unknown. */
unsigned long long
PhysicalMemoryBytes();

/** Resident memory of this process now in bytes (Linux: /proc/self/statm; macOS: task_info;
 * Windows: the working set), 0 if unknown. */
unsigned long long
ResidentMemoryBytes();

} // namespace dgi

#endif
