// The progress observer OnProgress, RaiseIfStopped and CheckProgress (discinterpProgress.h).
#include "discinterpProgress.h"

#include "discinterpArrays.h"

#include "itkProcessObject.h"

namespace discinterp
{

void
OnProgress(itk::Object * caller, const itk::EventObject &, void * data)
{
  auto *                      state = static_cast<ProgressState *>(data);
  auto *                      process = static_cast<itk::ProcessObject *>(caller);
  std::lock_guard<std::mutex> lock(state->Mutex);
  if (state->Cancelled || state->Pending)
  {
    process->AbortGenerateDataOn();
    return;
  }
  const float            p = state->RunProgress ? state->RunProgress(process) : process->GetProgress();
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0)
  {
    state->Pending = std::make_unique<py::error_already_set>();
    process->AbortGenerateDataOn();
    return;
  }
  if (state->Callback.is_none() || !(p > state->Last))
  {
    return;
  }
  state->Last = p;
  try
  {
    py::object answer = state->Callback(p);
    if (answer.ptr() == Py_False)
    {
      state->Cancelled = true;
      process->AbortGenerateDataOn();
    }
  }
  catch (py::error_already_set & e)
  {
    state->Pending = std::make_unique<py::error_already_set>(std::move(e));
    process->AbortGenerateDataOn();
  }
}

void
RaiseIfStopped(ProgressState & state)
{
  if (state.Pending)
  {
    py::error_already_set e = std::move(*state.Pending);
    state.Pending.reset();
    throw e;
  }
  if (state.Cancelled)
  {
    throw CancelledError("interpolation cancelled: the progress callback returned False");
  }
}

void
CheckProgress(const py::object & progress)
{
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
  {
    throw py::type_error("progress must be None or a callable taking a float from 0 to 1; got " + Repr(progress));
  }
}

} // namespace discinterp
