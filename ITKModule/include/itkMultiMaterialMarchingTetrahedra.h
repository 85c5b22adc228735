/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkMultiMaterialMarchingTetrahedra_h
#define itkMultiMaterialMarchingTetrahedra_h

#include "itkMarchingTetrahedra.h"

#include <cstdint>
#include <functional>
#include <vector>

// Marching tetrahedra over a field of materials: the surfaces of all labels of a map from one
// lattice pass, meeting without gaps or overlaps. The code is compiled in
// ITKModule/src/itkMultiMaterialMarchingTetrahedra.cxx.

namespace dgi
{

/** The function that places the crossings of a lattice edge whose two points hold different
 * materials a >= 1 and b (0: outside): positive on a's side, negative on b's, zero on their
 * interface. For b = 0, the union's signed distance (inside > 0); for two labels, the
 * difference of their interpolated distances D_a - D_b, so f(x, b, a) = -f(x, a, b) (each
 * lattice point's difference is evaluated once for both orders).
 * \ingroup DiscGuidedInterpolation */
using MaterialFunction = std::function<double(const section_math::Vec3 &, std::uint32_t, std::uint32_t)>;

/** Marching tetrahedra on a BCC lattice whose points hold materials (0 outside, 1 .. M the
 * labels): the closed, oriented surface of every label, as one mesh per label (mesh l - 1 is
 * material l), from one pass over the lattice.
 *
 * The tetrahedra are those of MarchingTetrahedra. A lattice edge between two materials has one
 * crossing, shared by every tetrahedron around the edge: linear in the points' `values` (the
 * union's distance) where one side is outside, linear in `function` (D_a - D_b) at the two points
 * between two labels; refined by one step of regula falsi on `function` where RefineCrossings is
 * on. A tetrahedron with two materials gives the triangles of plain marching tetrahedra between
 * them. One with three or four has a point where they meet on each face that holds three
 * materials (the mean of the face's three crossings) and one inside (the mean of those face
 * points); its interfaces are the fans from the inner point over the segments each face's
 * crossings make. Faces are cut the same way from either side, so the interfaces close up; the
 * meshes of two labels that touch share the triangles of their interface (in opposite
 * orientations), so the label meshes' volumes add up to the volume of the union's mesh.
 *
 * With Regularise on, the guarded merge of MarchingTetrahedraParameters runs once on all the
 * interfaces together (so both labels of an interface keep the same triangles); a merge of two
 * vertices that both lie where several interfaces meet is not made, which keeps every label's
 * mesh manifold. `values` and `materials` hold one entry per lattice point (corners, then
 * centres); a point's material is 0 exactly where its value is negative. Points on the lattice's
 * border must be outside (material 0). The meshes do not depend on the number of threads.
 * \ingroup DiscGuidedInterpolation */
std::vector<TriangleMesh>
MultiMaterialMarchingTetrahedra(const BCCLattice &                   lattice,
                                const std::uint16_t *                materials,
                                const float *                        values,
                                std::size_t                          numberOfLabels,
                                const MaterialFunction &             function,
                                const MarchingTetrahedraParameters & parameters = MarchingTetrahedraParameters(),
                                itk::MultiThreaderBase *             threader = nullptr,
                                const SurfaceProgress &              progress = {});

} // namespace dgi

#endif
