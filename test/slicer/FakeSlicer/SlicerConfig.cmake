# A stand-in for the SlicerConfig.cmake of a Slicer build tree, for the test
# SlicerExtension.Configures (test/slicer/CheckSlicerExtension.cmake): configuring the project
# with -DSlicer_DIR=<this folder> runs the project's Slicer branch for real, with the Slicer
# macros it calls replaced by ones that check their arguments the way Slicer's do and record
# them. It builds nothing of Slicer; it is not a Slicer.
set(Slicer_FOUND TRUE)
set(Slicer_USE_FILE ${CMAKE_CURRENT_LIST_DIR}/UseSlicer.cmake)
set(Slicer_EXTENSION_GENERATE_CONFIG ${CMAKE_CURRENT_LIST_DIR}/GenerateExtensionConfig.cmake)
set(Slicer_EXTENSION_CPACK ${CMAKE_CURRENT_LIST_DIR}/ExtensionCPack.cmake)
# Folders of a Slicer 5.2 build tree and package, as Slicer names them.
set(Slicer_QTSCRIPTEDMODULES_LIB_DIR lib/Slicer-5.2/qt-scripted-modules)
set(Slicer_INSTALL_QTSCRIPTEDMODULES_LIB_DIR lib/Slicer-5.2/qt-scripted-modules)
set(Slicer_CLIMODULES_BIN_DIR lib/Slicer-5.2/cli-modules)
set(Slicer_INSTALL_CLIMODULES_BIN_DIR lib/Slicer-5.2/cli-modules)
