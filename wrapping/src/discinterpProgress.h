// Progress, cancel and Ctrl-C while the filter runs with the GIL released: the state an observer
// of the filter's ProgressEvent shares with the caller (ProgressState), the observer (OnProgress,
// which re-acquires the GIL only to call the progress callback and to check for Ctrl-C), the
// exception it leads to (CancelledError, raised as discinterp.Cancelled, or what the callback
// raised: RaiseIfStopped), and the check of the progress argument (CheckProgress).
#ifndef discinterpProgress_h
#define discinterpProgress_h

#include "itkEventObject.h"
#include "itkObject.h"

#include "itkProcessObject.h"

#include <pybind11/pybind11.h>

#include <memory>
#include <functional>
#include <mutex>
#include <stdexcept>

namespace py = pybind11;

namespace discinterp
{

/** Raised as discinterp.Cancelled (a RuntimeError). */
class CancelledError : public std::runtime_error
{
public:
  using std::runtime_error::runtime_error;
};

/** What the progress observer and the caller share during one filter update. */
struct ProgressState
{
  py::object                             Callback; // None or a callable(float)
  std::mutex                             Mutex;
  float                                  Last = -1.0f;
  bool                                   Cancelled = false;
  std::unique_ptr<py::error_already_set> Pending; // raised by the callback, or KeyboardInterrupt
  /** The progress of the whole run at a progress event of one of its filters (empty: that
   * filter's own progress). */
  std::function<float(const itk::ProcessObject *)> RunProgress;
};

/** The filter's progress observer (itk::CStyleCommand, client data a ProgressState): aborts the
 * filter when cancelled, on Ctrl-C or when the callback raised. */
void
OnProgress(itk::Object * caller, const itk::EventObject &, void * data);

/** After an update, with the GIL held: raises what the callback raised, or Cancelled. */
void
RaiseIfStopped(ProgressState & state);

/** TypeError unless `progress` is None or a callable. */
void
CheckProgress(const py::object & progress);

} // namespace discinterp

#endif
