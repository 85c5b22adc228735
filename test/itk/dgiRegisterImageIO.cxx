// Inside ITK's build (the remote module's test driver, test/CMakeLists.txt): the image IO the
// filters' tests read their data with (NIfTI, NRRD), registered before the tests run. The
// standalone build registers ITK's IO factories through ITK_USE_FILE instead.
#include "itkNiftiImageIOFactory.h"
#include "itkNrrdImageIOFactory.h"

namespace
{
struct RegisterImageIO
{
  RegisterImageIO()
  {
    itk::NiftiImageIOFactory::RegisterOneFactory();
    itk::NrrdImageIOFactory::RegisterOneFactory();
  }
} s_RegisterImageIO;
} // namespace
