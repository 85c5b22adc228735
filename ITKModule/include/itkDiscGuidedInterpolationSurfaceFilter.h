/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkDiscGuidedInterpolationSurfaceFilter_h
#define itkDiscGuidedInterpolationSurfaceFilter_h

#include "itkDiscGuidedInterpolatedDistance.h"
#include "itkDiscGuidedInterpolationMemory.h"
#include "itkMarchingTetrahedra.h"
#include "itkMultiMaterialMarchingTetrahedra.h"
#include "itkProcessObject.h"

#include <array>
#include <atomic>
#include <vector>

namespace itk
{

/** \class DiscGuidedInterpolationSurfaces
 * \brief The surface filter's output: one triangle mesh per label, as a pipeline data object.
 * \ingroup DiscGuidedInterpolation
 */
class DiscGuidedInterpolationSurfaces : public DataObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(DiscGuidedInterpolationSurfaces);

  using Self = DiscGuidedInterpolationSurfaces;
  using Superclass = DataObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;
  using MeshListType = std::vector<dgi::TriangleMesh>;

  itkNewMacro(Self);
  itkTypeMacro(DiscGuidedInterpolationSurfaces, DataObject);

  /** The meshes, one per label. */
  const MeshListType &
  Get() const
  {
    return m_Meshes;
  }
  void
  Set(MeshListType meshes)
  {
    m_Meshes = std::move(meshes);
    this->Modified();
  }

  /** Frees the meshes (the pipeline's release of this data). */
  void
  Initialize() override
  {
    Superclass::Initialize();
    m_Meshes.clear();
  }

protected:
  DiscGuidedInterpolationSurfaces() = default;
  ~DiscGuidedInterpolationSurfaces() override = default;

private:
  MeshListType m_Meshes;
};

/** \class DiscGuidedInterpolationSurfaceFilter
 * \brief Closed surfaces of every interpolated label: regularised marching tetrahedra on a
 * body-centred cubic lattice that samples the interpolated signed distance itself.
 *
 * Inputs: the dense label map of DiscGuidedInterpolationImageFilter (its grid frames the
 * lattice, and its label boundaries tell where the surfaces can be), and that filter's
 * interpolated distance (GetDistanceOutput, with KeepDistanceFunction on):
 * \code
 *   interpolation->KeepDistanceFunctionOn();
 *   surfaces->SetInput(interpolation->GetOutput());
 *   surfaces->SetDistance(interpolation->GetDistanceOutput());
 *   surfaces->Update(); // updates the interpolation first
 * \endcode
 * Output: one closed, oriented triangle mesh per label, in the order of the distance's labels,
 * physical LPS coordinates, outward normals (a label on no section has an empty mesh). The
 * surfaces close half a slice beyond the outermost annotated slices, where the voxels of those
 * slices end, and half a voxel beyond the grid's border.
 *
 * Passes, per label: the lattice over the label's sections and their neighbours grown by the
 * largest correspondence (LabelLattice), its memory (CheckLatticeMemory), the blocks of the
 * dense map near the label's boundary (BlockStates), the distance sampled on the lattice near
 * them (SampleLattice), then MarchingTetrahedra.
 *
 * With SharedSurfaces on (the default) and several labels interpolated as one sequence, the
 * same passes run once for all labels (GenerateSharedSurfaces): one lattice over all of them,
 * the blocks near any boundary between labels or with the outside (BlockMaterials), the label
 * and the union's distance sampled at each lattice point (SampleMaterials), then
 * MultiMaterialMarchingTetrahedra. Two labels that touch then share their interface: no gap and
 * no overlap between their meshes, whose volumes add up to the union's.
 * \ingroup DiscGuidedInterpolation
 */
template <typename TLabelImage>
class ITK_TEMPLATE_EXPORT DiscGuidedInterpolationSurfaceFilter : public ProcessObject
{
public:
  ITK_DISALLOW_COPY_AND_MOVE(DiscGuidedInterpolationSurfaceFilter);

  static_assert(TLabelImage::ImageDimension == 3, "DiscGuidedInterpolationSurfaceFilter takes 3-D label maps");

  using Self = DiscGuidedInterpolationSurfaceFilter;
  using Superclass = ProcessObject;
  using Pointer = SmartPointer<Self>;
  using ConstPointer = SmartPointer<const Self>;

  using LabelImageType = TLabelImage;
  using LabelType = typename TLabelImage::PixelType;
  using DistanceType = DiscGuidedInterpolatedDistance<LabelType>;
  using MeshListType = std::vector<dgi::TriangleMesh>;
  using MeshListObjectType = DiscGuidedInterpolationSurfaces;
  using MemoryEstimate = DiscGuidedInterpolationMemoryEstimate;

  itkNewMacro(Self);
  itkTypeMacro(DiscGuidedInterpolationSurfaceFilter, ProcessObject);

  /** The dense label map the distance was sampled onto. */
  void
  SetInput(const LabelImageType * labelMap)
  {
    this->ProcessObject::SetNthInput(0, const_cast<LabelImageType *>(labelMap));
  }
  const LabelImageType *
  GetInput() const
  {
    return itkDynamicCastInDebugMode<const LabelImageType *>(this->ProcessObject::GetInput(0));
  }

  /** The interpolated distance (DiscGuidedInterpolationImageFilter::GetDistanceOutput). */
  void
  SetDistance(const DistanceType * distance)
  {
    this->ProcessObject::SetInput("Distance", const_cast<DistanceType *>(distance));
  }
  const DistanceType *
  GetDistance() const
  {
    return itkDynamicCastInDebugMode<const DistanceType *>(this->ProcessObject::GetInput("Distance"));
  }

  /** Cell size of the BCC lattice in mm; <= 0 (default) takes the finest spacing of the map. */
  itkSetMacro(SurfaceSpacing, double);
  itkGetConstMacro(SurfaceSpacing, double);

  /** Marching tetrahedra's parameters (regularisation on or off, merge guard, refinement). */
  void
  SetSurfaceParameters(const dgi::MarchingTetrahedraParameters & parameters)
  {
    m_SurfaceParameters = parameters;
    this->Modified();
  }
  const dgi::MarchingTetrahedraParameters &
  GetSurfaceParameters() const
  {
    return m_SurfaceParameters;
  }

  /** Evaluate the interpolated distance only on the lattice points near the boundary of each
   * label in the dense map (blocks of at least 2 voxels that hold it or touch it from the other
   * side); every other point takes its block's side. The band grows block by block wherever an
   * evaluated point has a lattice neighbour that took the other side, within the blocks around
   * the boundary (a label whose band would grow beyond them is sampled everywhere), so the
   * surfaces are those of sampling everywhere (a test compares them). Default on; off samples
   * every lattice point. */
  itkSetMacro(SparseSurfaceSampling, bool);
  itkGetConstMacro(SparseSurfaceSampling, bool);
  itkBooleanMacro(SparseSurfaceSampling);

  /** Make the surfaces of all labels together, from one lattice whose points take the label of
   * the dense map's rule (the union's distance, then the label of largest distance), so that
   * neighbouring labels' meshes share the interface between them (MultiMaterialMarchingTetrahedra).
   * Default on; it applies to maps of several labels interpolated as one sequence (slices along
   * one axis, or one set of oriented sections, with shared label slices). Off, or otherwise,
   * each label's surface is the zero level of its own surface distance, min(D_union, D_label -
   * max of the others), made on its own lattice: the meshes of two touching labels then leave
   * thin gaps along the lines where they meet the outside. */
  itkSetMacro(SharedSurfaces, bool);
  itkGetConstMacro(SharedSurfaces, bool);
  itkBooleanMacro(SharedSurfaces);

  /** Memory budget in bytes (0, the default: no limit). Before each label's lattice is
   * allocated, its lattice and mesh, the meshes before it and the interpolation the distance
   * holds are estimated; above the budget the filter throws itk::MemoryAllocationError. */
  itkSetMacro(MemoryBudget, SizeValueType);
  itkGetConstMacro(MemoryBudget, SizeValueType);
  /** After an update (or a refusal): the largest estimate in bytes, and that estimate. */
  itkGetConstMacro(EstimatedMemory, SizeValueType);
  const MemoryEstimate &
  GetMemoryEstimate() const
  {
    return m_MemoryEstimate;
  }

  /** After an update: lattice points of all labels, and how many of them the interpolated
   * distance was evaluated at. */
  itkGetConstMacro(SurfaceLatticePoints, SizeValueType);
  itkGetConstMacro(SurfaceEvaluatedPoints, SizeValueType);

  /** The meshes, one per label of the distance (GetLabels), as a pipeline output. */
  MeshListObjectType *
  GetOutput()
  {
    return itkDynamicCastInDebugMode<MeshListObjectType *>(this->ProcessObject::GetOutput(0));
  }
  /** After an update: the meshes, in the order of GetLabels. */
  const MeshListType &
  GetSurfaces() const
  {
    return itkDynamicCastInDebugMode<const MeshListObjectType *>(this->ProcessObject::GetOutput(0))->Get();
  }
  /** After an update: the labels of the meshes. */
  const std::vector<LabelType> &
  GetLabels() const
  {
    return m_Labels;
  }

protected:
  DiscGuidedInterpolationSurfaceFilter();
  ~DiscGuidedInterpolationSurfaceFilter() override = default;

  void
  VerifyPreconditions() ITKv5_CONST override;

  void
  GenerateInputRequestedRegion() override;

  void
  GenerateData() override;

  DataObject::Pointer
  MakeOutput(DataObjectPointerArraySizeType index) override;
  // ProcessObject's overloads by name stay visible (protected here), as ITK's itkMeshSource.h and
  // itkImageToVTKImageFilter.h do: no -Woverloaded-virtual.
  using Superclass::MakeOutput;
  using Superclass::SetInput;

  void
  PrintSelf(std::ostream & os, Indent indent) const override;

private:
  using Vec3 = dgi::section_math::Vec3;

  /** The lattice's frame: the label map's grid (first voxel, axes, spacing, size), the cell,
   * and how far the interpolated objects reach beyond their sections. */
  struct Frame
  {
    Vec3                       Origin;
    std::array<Vec3, 3>        Axes;
    std::array<double, 3>      Spacing;
    std::array<std::size_t, 3> Size;
    double                     Cell = 0.0;
    double                     Reach = 0.0;
    double                     Cap = 0.0;
    double                     Pixel = 0.0;

    /** The voxel index along axis d nearest to frame coordinate u (mm), clamped to the grid. */
    std::size_t
    VoxelOf(double u, unsigned int d) const
    {
      const double x = std::round(u / Spacing[d]);
      return x <= 0.0 ? 0 : std::min(Size[d] - 1, static_cast<std::size_t>(x));
    }

    /** The signed distance of frame coordinate u (mm along axis d) to the nearer of the grid
     * box's two faces across axis d, half a voxel beyond the first and the last voxel (positive
     * inside). */
    double
    FaceDistance(double u, unsigned int d) const
    {
      return std::min(u + 0.5 * Spacing[d], (static_cast<double>(Size[d]) - 0.5) * Spacing[d] - u);
    }
  };

  /** A label's lattice and its box in frame coordinates (mm along the axes from the origin);
   * the lattice is part of the label's whole lattice, which starts at Start. */
  struct LabelLattice
  {
    dgi::BCCLattice Lattice;
    Vec3            Lo;
    Vec3            Hi;
    Vec3            Start;

    /** Frame coordinate along axis d of the label lattice's index u (cells; centres at halves). */
    double
    Coordinate(unsigned int d, double u) const
    {
      return Start[d] + (static_cast<double>(Lattice.First[d]) + u) * Lattice.Spacing;
    }
  };

  /** The blocks of the label map that SampleLattice evaluates: their size and count per axis,
   * the range of them that BlockStates looked at ([From, To) per axis) and each block's state
   * (see BlockStates; 0 beyond the range). */
  struct Blocks
  {
    std::array<std::size_t, 3> Size;
    std::array<std::size_t, 3> Count;
    std::array<std::size_t, 3> From;
    std::array<std::size_t, 3> To;
    std::vector<std::uint8_t>  State;
    std::vector<std::uint16_t> Material; // BlockMaterials: the material of a block of one material
  };

  /** The material of a label map block that holds voxels of several (BlockMaterials). */
  static constexpr std::uint16_t Mixed = 0xFFFF;
  /** All labels at once, for MakeLabelLattice. */
  static constexpr std::size_t AllLabels = std::numeric_limits<std::size_t>::max();

  Frame
  MakeFrame() const;

  /** The surfaces of all labels together (see SharedSurfaces); true where they apply. */
  bool
  GenerateSharedSurfaces(const Frame & frame, MeshListType & meshes);

  /** Blocks around every boundary of the dense map (between labels, or with the outside): 4 on
   * one (several materials, or one next to a block of another), 5 around them (where the band
   * may grow), 0 skipped; with the material of each block that holds only one (0 outside, label
   * index + 1). */
  Blocks
  BlockMaterials(const Frame & frame, const LabelLattice & lattice);

  /** The union's distance and the material (0, or label index + 1) of every lattice point:
   * evaluated on the points of the blocks on a boundary and of those the band grows into
   * (GrowBand: where a lattice edge joins an evaluated point to one of another material that
   * took its block's; every point where `everywhere`), the block's material elsewhere; capped by
   * the grid's box and outside on the lattice's border as in SampleLattice. Returns false where
   * the band would grow beyond the blocks around the boundaries. */
  bool
  SampleMaterials(const Frame &        frame,
                  const LabelLattice & lattice,
                  const Blocks &       blocks,
                  bool                 everywhere,
                  float *              values,
                  std::uint16_t *      materials,
                  std::size_t &        evaluatedPoints,
                  float                from,
                  float                to);

  /** 3 x 3 x 3 minimum or maximum of one value per block, over the blocks of `blocks`' range (the
   * others keep `in`'s value). */
  template <typename T>
  std::vector<T>
  FilterBlocks(const Blocks & blocks, const std::vector<T> & in, bool max) const;

  /** The signed distance of a frame point (mm along the axes) to the label map's box, where the
   * surfaces close half a voxel beyond the last voxels. */
  double
  BoxDistance(const Frame & frame, const double u[3]) const;

  /** The lattice of label l (AllLabels: of all labels), or false where no section holds it. */
  bool
  MakeLabelLattice(const Frame & frame, std::size_t l, LabelLattice & result) const;

  /** The lattice of a box (Lo, Hi): the label lattice's points (from Start) from Lo, moved down to
   * one of them, to Hi. */
  void
  SetLatticeBox(const Frame & frame, LabelLattice & result) const;

  /** Shrinks a label's lattice to the blocks that may be evaluated and the blocks inside, and 3
   * cells around them. */
  void
  CropToEvaluatedBlocks(const Frame & frame, const Blocks & blocks, LabelLattice & result) const;

  /** Refuses a lattice (and its mesh, with the meshes of the labels before it) above the budget;
   * l: the label (AllLabels: all labels' lattice, with a material per point). */
  void
  CheckLatticeMemory(const Frame & frame, const LabelLattice & lattice, std::size_t l, const MeshListType & meshes);

  /** The blocks of the label map (of at least 2 voxels, and one lattice cell and a voxel) and the
   * range of them around a lattice's box, two more on each side; no states. */
  Blocks
  BlockGrid(const Frame & frame, const LabelLattice & lattice) const;

  /** The label map's blocks around label l's boundary, within its lattice's box: 4 on it (both
   * sides, or next to a block of the other side), 5 and 6 the blocks around them (outside,
   * inside) that SampleLattice may add, 0 and 1 skipped (outside, inside). */
  Blocks
  BlockStates(const Frame & frame, const LabelLattice & lattice, std::size_t l);

  /** The distance of label l on every lattice point: evaluated on the points of the blocks on
   * its boundary and of the blocks that the band grows into (GrowBand; every point where
   * `everywhere`), the block's side elsewhere, capped by the grid's box and forced outside on the
   * lattice's border. Returns false where the band would grow into a block beyond those around
   * the boundary. Progress from `from` to `to` in batches of lattice slices (and an abort stops
   * it). */
  bool
  SampleLattice(const Frame &        frame,
                const LabelLattice & lattice,
                const Blocks &       blocks,
                std::size_t          l,
                bool                 everywhere,
                float *              values,
                std::size_t &        evaluatedPoints,
                float                from,
                float                to);

  /** fn(centre, k) for every slice k of the lattice's corners (centre false) and of its centres,
   * in parallel, with progress from `from` to `to` between batches of slices (and an abort
   * honoured). */
  template <typename TFunction>
  void
  ForEachLatticeSlice(const dgi::BCCLattice & lattice, float from, float to, TFunction && fn);

  /** The distance of label l along one lattice row (`row`, one value a point; point i at x0 +
   * (First[0] + i) cells, x0 the whole lattice's first point of the row): points of blocks on the
   * boundary (`kind` 4) get the distance, in runs; the others their block's side as far (`kind`
   * 1 or 6) or -far. Adds the evaluated points to `count`. */
  void
  EvaluateRow(const dgi::BCCLattice &           lattice,
              const Vec3 &                      x0,
              const std::vector<std::uint8_t> & kind,
              std::size_t                       l,
              float                             far,
              std::vector<float> &              row,
              std::size_t &                     count) const;

  /** The distance of label l on points first .. last-1 of a lattice row (x0 as in EvaluateRow). */
  void
  EvaluateRun(const dgi::BCCLattice & lattice,
              const Vec3 &            x0,
              std::size_t             first,
              std::size_t             last,
              std::size_t             l,
              float *                 out) const;

  /** The block of each lattice point, axis by axis (corners and centres), the points of each
   * block along each axis ([CornerFrom, CornerTo) of corners, and of centres), and each point
   * coordinate's Frame::FaceDistance (a point's box distance, BoxDistance, is the smallest of its
   * three: BoxDistanceOf). */
  struct PointBlocks
  {
    std::array<std::vector<std::size_t>, 3> Corner, Centre;
    std::array<std::vector<std::size_t>, 3> CornerFrom, CornerTo, CentreFrom, CentreTo;
    std::array<std::vector<double>, 3>      CornerBox, CentreBox;
  };
  PointBlocks
  MakePointBlocks(const Frame & frame, const LabelLattice & lattice, const Blocks & blocks) const;

  /** BoxDistance of lattice point (i, j, k) (of corners or of centres), from the tables. */
  static double
  BoxDistanceOf(const PointBlocks & pointBlocks, bool centre, std::size_t i, std::size_t j, std::size_t k);

  /** Whether lattice point (i, j, k) (of corners or of centres) lies on the lattice's two outer
   * layers, where StoredValue forces it outside: the tetrahedra end at the outer cells' centres,
   * whose faces reach the second layer of corners. */
  static bool
  OnBorder(const dgi::BCCLattice & lattice, bool centre, std::size_t i, std::size_t j, std::size_t k);

  /** Whether lattice point (i, j, k) (of corners or of centres) lies on or beyond the grid box's
   * faces, where the box caps its value to 0 or below (beyond them it is outside whatever its
   * distance; on them a point that took its block's side keeps it unchecked), or on the
   * lattice's border, forced outside (see StoredValue). */
  static bool
  Fixed(const PointBlocks &     pointBlocks,
        const dgi::BCCLattice & lattice,
        bool                    centre,
        std::size_t             i,
        std::size_t             j,
        std::size_t             k);

  /** Grows the evaluated band from the blocks on a boundary (state 4, whose points are
   * evaluated already) until no lattice edge joins an evaluated point to a point that is not
   * evaluated of another class (classOf(id): the side, or the material). evaluate(centre,
   * first, last, j, k) evaluates and stores points first .. last-1 of row j of layer k. Grows
   * only into blocks that `mayAdd`(block) allows, and returns false where it would have to grow
   * into another (a point on the grid box's faces or beyond, or on the lattice's border, Fixed,
   * does not ask for its block). */
  template <typename TClassOf, typename TMayAdd, typename TEvaluate>
  bool
  GrowBand(const LabelLattice & lattice,
           const Blocks &       blocks,
           const PointBlocks &  pointBlocks,
           TClassOf &&          classOf,
           TMayAdd &&           mayAdd,
           TEvaluate &&         evaluate);

  /** The stored value of lattice point (i, j, k) (of corners or of centres) whose distance is v,
   * as StoreRow stores it. */
  float
  StoredValue(const LabelLattice & labelLattice,
              const PointBlocks &  pointBlocks,
              bool                 centre,
              std::size_t          i,
              std::size_t          j,
              std::size_t          k,
              float                v) const;

  /** Writes a row of the lattice's values (row j of layer k, of corners or of centres): capped by
   * the signed distance to the label map's box, which closes objects that touch the grid's
   * border half a voxel beyond its last voxels, and forced outside on the lattice's two outer
   * layers, where the tetrahedra end. */
  void
  StoreRow(const LabelLattice &       labelLattice,
           const PointBlocks &        pointBlocks,
           bool                       centre,
           std::size_t                j,
           std::size_t                k,
           const std::vector<float> & row,
           float *                    values) const;

  double                            m_SurfaceSpacing{ 0.0 };
  dgi::MarchingTetrahedraParameters m_SurfaceParameters;
  bool                              m_SparseSurfaceSampling{ true };
  bool                              m_SharedSurfaces{ true };
  SizeValueType                     m_MemoryBudget{ 0 };
  SizeValueType                     m_EstimatedMemory{ 0 };
  MemoryEstimate                    m_MemoryEstimate;
  SizeValueType                     m_SurfaceLatticePoints{ 0 };
  SizeValueType                     m_SurfaceEvaluatedPoints{ 0 };
  std::vector<LabelType>            m_Labels;
};

} // namespace itk

#ifndef ITK_MANUAL_INSTANTIATION
#  include "itkDiscGuidedInterpolationSurfaceFilter.hxx"
#endif

#endif
