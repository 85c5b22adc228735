<?xml version="1.0" encoding="utf-8"?>
<!-- The Slicer execution model description of the DiscGuidedInterpolation command line.
     CMake substitutes the @-variables and embeds the result in the executable, which prints it
     when run with the option xml (that is how 3D Slicer discovers a CLI module). Each parameter
     is an option the tool has: a longflag is the tool's option name with each hyphen spelled as
     an underscore (Slicer's longflags allow only letters, digits and underscores); the tool
     accepts both spellings. -->
<executable>
  <category>Segmentation</category>
  <title>Disc-guided Interpolation</title>
  <description><![CDATA[Dense label map from a sparsely annotated one (a structure outlined on a few slices) by region-correspondence, maximal-disc-guided shape-based interpolation (Treece, Prager, Gee, Berman: Surface interpolation from sparse cross-sections using region correspondence). Optionally the closed surface of the interpolated structure and a JSON report of volumes.]]></description>
  <version>@PROJECT_VERSION@</version>
  <documentation-url>@DGI_HOMEPAGE@</documentation-url>
  <license>Apache-2.0</license>
  <contributor>DiscGuidedInterpolation developers</contributor>
  <acknowledgements><![CDATA[Implements the method of G. M. Treece, R. W. Prager, A. H. Gee and L. Berman (Medical Image Analysis, 2000), with the earlier disc-guided method, centroid-guided and plain shape-based interpolation for comparison.]]></acknowledgements>

  <parameters>
    <label>Input and output</label>
    <description><![CDATA[The sparse label map, the dense result and the optional surface and report.]]></description>
    <image type="label">
      <name>inputVolume</name>
      <label>Sparse label map</label>
      <channel>input</channel>
      <longflag>input</longflag>
      <description><![CDATA[Label map annotated on some slices (integer labels, 0 is the background). Leave it empty to interpolate oriented sections instead (below).]]></description>
    </image>
    <image type="label">
      <name>outputVolume</name>
      <label>Dense label map</label>
      <channel>output</channel>
      <index>0</index>
      <description><![CDATA[The interpolated label map, with the input's geometry and pixel type. Annotated slices are reproduced exactly.]]></description>
    </image>
    <geometry type="model" fileExtensions=".vtk">
      <name>surface</name>
      <label>Surface model</label>
      <channel>output</channel>
      <longflag>surface</longflag>
      <description><![CDATA[Closed surface of each interpolated label (regularised marching tetrahedra on a body-centred cubic lattice), LPS coordinates, outward normals. With several labels, all of them in this one model, each triangle's label in the cell array Label (color the model by it); or see Surface per label.]]></description>
    </geometry>
    <file fileExtensions=".json">
      <name>report</name>
      <label>Report (JSON)</label>
      <channel>output</channel>
      <longflag>report</longflag>
      <description><![CDATA[JSON report: per label the voxel count and voxel volume (with an output surface also the mesh volume, triangles and topology); method, parameters, annotated slices and timings.]]></description>
    </file>
  </parameters>

  <parameters>
    <label>Interpolation</label>
    <description><![CDATA[Method, slice axis, labels and annotated slices.]]></description>
    <string-enumeration>
      <name>method</name>
      <label>Method</label>
      <longflag>method</longflag>
      <description><![CDATA[disc-aligned: disc correspondence after a region-level alignment (default); disc: disc correspondence with internal and external maximal discs (the paper's method); disc-1999: local centroids of internal discs (the earlier method); centroid: centroid-guided; shape: plain shape-based interpolation.]]></description>
      <default>disc-aligned</default>
      <element>disc-aligned</element>
      <element>disc</element>
      <element>disc-1999</element>
      <element>centroid</element>
      <element>shape</element>
    </string-enumeration>
    <string-enumeration>
      <name>axis</name>
      <label>Slice axis</label>
      <longflag>axis</longflag>
      <description><![CDATA[Image index axis along which the annotated slices are stacked (0, 1 or 2), or auto: the axis whose occupied slices fill the smallest fraction of their span.]]></description>
      <default>auto</default>
      <element>auto</element>
      <element>0</element>
      <element>1</element>
      <element>2</element>
    </string-enumeration>
    <string-enumeration>
      <name>labelSlices</name>
      <label>Label slices</label>
      <longflag>label_slices</longflag>
      <description><![CDATA[Which slices count as annotated for each label. shared: every slice that holds any label is annotated for every label, and a label absent from it ends there (fading out by mid-gap; tiled atlases, structures drawn together). per-label: each label between its own slices only (the liver drawn on slices 10, 20, 30 and a kidney on 15 and 25). auto: per-label where the labels' own slices interleave, else shared.]]></description>
      <default>auto</default>
      <element>auto</element>
      <element>shared</element>
      <element>per-label</element>
    </string-enumeration>
    <integer-vector>
      <name>labels</name>
      <label>Labels</label>
      <longflag>labels</longflag>
      <description><![CDATA[Labels to interpolate, comma separated (empty: every non-zero label). Voxels of the other labels are kept as they are.]]></description>
      <default></default>
    </integer-vector>
    <integer-vector>
      <name>slices</name>
      <label>Annotated slices</label>
      <longflag>slices</longflag>
      <description><![CDATA[Annotated slice indices along the slice axis, comma separated (needs a slice axis other than auto; empty: the slices holding a label). A listed empty slice caps the object there.]]></description>
      <default></default>
    </integer-vector>
  </parameters>

  <parameters>
    <label>Oriented sections</label>
    <description><![CDATA[Instead of a sparse label map (leave it empty): cross-sections in any orientation (freehand 3-D ultrasound, oblique annotations), and the output grid from a reference image or a spacing. The slice axis and annotated slices above do not apply to them.]]></description>
    <file fileExtensions=".txt,.seq.mha,.seq.nrrd,.vtk,.vtp,.dcm">
      <name>sections</name>
      <label>Sections</label>
      <channel>input</channel>
      <longflag>sections</longflag>
      <description><![CDATA[A text file naming single-slice images in sweep order (one a line, relative to its folder); a tracked sequence (.seq.mha, .seq.nrrd with Seq_FrameNNNN_ImageToReferenceTransform per frame); closed planar contours (.vtk, .vtp polylines, label in the cell array Label); or a DICOM RT structure set (.dcm: each ROI with closed planar contours a label in ROI order, its name and colour in the report).]]></description>
    </file>
    <boolean>
      <name>skipInvalidContours</name>
      <label>Skip invalid contours</label>
      <longflag>skip_invalid_contours</longflag>
      <description><![CDATA[With an RT structure set: leave out a defective contour (fewer than three points, ContourData that disagree with NumberOfContourPoints, not planar, self-intersecting) with a note, instead of refusing the file.]]></description>
      <default>false</default>
    </boolean>
    <file fileExtensions=".dcm">
      <name>rtstructOut</name>
      <label>Output structure set</label>
      <channel>output</channel>
      <longflag>rtstruct_out</longflag>
      <description><![CDATA[With an RT structure set: the interpolated structures as a new structure set (closed planar contours traced from the interpolated distance on every slice of the output grid along the contours' normal; same ROI names, numbers and colours, patient, study and frame of reference).]]></description>
    </file>
    <double>
      <name>contourSpacing</name>
      <label>Contour spacing (mm)</label>
      <longflag>contour_spacing</longflag>
      <description><![CDATA[With an output structure set: its planes' spacing along the contours' normal; 0: the output grid's slices.]]></description>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>100</maximum>
        <step>0.1</step>
      </constraints>
    </double>
    <image type="scalar">
      <name>reference</name>
      <label>Reference grid</label>
      <channel>input</channel>
      <longflag>reference</longflag>
      <description><![CDATA[With sections: the output grid is this image's (geometry only). Give it or an output spacing. (On the command line a structure set's grid may also be a DICOM CT series folder.)]]></description>
    </image>
    <double>
      <name>spacing</name>
      <label>Output spacing (mm)</label>
      <longflag>spacing</longflag>
      <description><![CDATA[With sections and no reference grid: the output grid is the sections' bounding box at this spacing; 0: not used.]]></description>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>100</maximum>
        <step>0.1</step>
      </constraints>
    </double>
  </parameters>

  <parameters>
    <label>Surface and performance</label>
    <description><![CDATA[Surface lattice, regularisation and threads.]]></description>
    <double>
      <name>surfaceSpacing</name>
      <label>Surface spacing (mm)</label>
      <longflag>surface_spacing</longflag>
      <description><![CDATA[Cell size of the surface lattice in mm; 0: the finest input spacing.]]></description>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>100</maximum>
        <step>0.1</step>
      </constraints>
    </double>
    <boolean>
      <name>surfacePerLabel</name>
      <label>Surface per label</label>
      <longflag>surface_per_label</longflag>
      <description><![CDATA[With several labels, write one model file per label (name-label<L>.vtk beside the surface file) instead of one model holding them all. Slicer loads only the single file into the output model.]]></description>
      <default>false</default>
    </boolean>
    <boolean>
      <name>plainSurface</name>
      <label>Plain surface</label>
      <longflag>plain_surface</longflag>
      <description><![CDATA[Plain marching tetrahedra without regularisation (for comparison).]]></description>
      <default>false</default>
    </boolean>
    <integer>
      <name>threads</name>
      <label>Threads</label>
      <longflag>threads</longflag>
      <description><![CDATA[Number of threads; 0: all cores.]]></description>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>128</maximum>
        <step>1</step>
      </constraints>
    </integer>
    <integer>
      <name>memoryLimit</name>
      <label>Memory limit (MB)</label>
      <longflag>memory_limit</longflag>
      <description><![CDATA[Refuse a run whose estimated memory exceeds this many megabytes (MiB), with a message naming the estimate, instead of being killed by the system; 0: 80% of the physical memory.]]></description>
      <default>0</default>
      <constraints>
        <minimum>0</minimum>
        <maximum>16777216</maximum>
        <step>1024</step>
      </constraints>
    </integer>
    <directory>
      <name>debugDir</name>
      <label>Debug pictures folder</label>
      <longflag>debug_dir</longflag>
      <description><![CDATA[Write PNG pictures of section pairs, their maximal discs and correspondences into this folder, created if missing (empty: none).]]></description>
      <default></default>
    </directory>
    <boolean hidden="true">
      <name>progress</name>
      <label>Progress</label>
      <longflag>progress</longflag>
      <description><![CDATA[Progress lines on stdout (filter-start, filter-progress, filter-end). Hidden and on, so that Slicer, which passes a true boolean as its bare flag, always gets progress.]]></description>
      <default>true</default>
    </boolean>
  </parameters>
</executable>
