// The export of a part's entry point (dgiParts.h) from its module.
#ifndef dgiPartExport_h
#define dgiPartExport_h

#ifdef _WIN32
#  define DGI_PART_EXPORT __declspec(dllexport)
#else
#  define DGI_PART_EXPORT __attribute__((visibility("default")))
#endif

#endif
