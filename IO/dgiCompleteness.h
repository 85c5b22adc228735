// Checks that an image file holds every byte of pixel data its header announces (ReadImage runs
// it beside ITK's read, and refuses the image when it fails): ITK's NIfTI and MetaImage readers
// read a short or cut-off file without complaint (the missing voxels zero), so a partial copy
// would be interpolated silently.
#ifndef dgiCompleteness_h
#define dgiCompleteness_h

#include <string>

namespace dgi
{

/** Throws InputError ("<role> <path> is truncated: ...") if the pixel data of the NIfTI
 * (.nii, .nii.gz), NRRD (.nrrd, .nhdr with raw or gzip data, attached or detached) or MetaImage
 * (.mha, .mhd, raw or compressed) file `path` is shorter than `bytes`, or if its compressed
 * stream ends before its end marker and checksum. Compressed data are inflated to check them
 * (nothing is kept). Other formats and encodings (ASCII, file lists, patterns) are left to ITK. */
void
CheckPixelDataComplete(const std::string & path, double bytes, const std::string & role);

} // namespace dgi

#endif
