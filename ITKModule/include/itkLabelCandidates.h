/*=========================================================================
 *  DiscGuidedInterpolation: region-correspondence shape-based interpolation.
 *  Licensed under the Apache License, Version 2.0.
 *=========================================================================*/
#ifndef itkLabelCandidates_h
#define itkLabelCandidates_h

#include "itkCrossSection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace dgi
{

/** \class LabelCandidates
 * \brief Which labels can be near a point of one section: a tile index of the labels' distances.
 *
 * A multi-label point takes the label of largest interpolated distance, and a label's surface
 * needs the largest distance of the other labels; over a tiled atlas of a hundred labels most
 * of them are far from any one point. The section's grid is cut into tiles of Tile x Tile
 * pixels; each tile lists, in label order, the labels whose distance can reach -Reach there,
 * with an upper bound of that label's distance (CrossSection::Sample, bilinear or by the
 * far-point rule) at every point of the tile. A label a tile does not list has a distance below
 * -Reach at every point of the tile. Points beyond the grid use its edge tiles (their distances
 * are no larger than at the edge).
 *
 * The bounds make the search exact (InterpolatedLabelFunction): a label whose bound along a
 * ray is below a distance already found cannot be the largest, so it is not sampled.
 * \ingroup DiscGuidedInterpolation */
class LabelCandidates
{
public:
  static constexpr std::size_t Tile = 8;

  struct Entry
  {
    std::uint32_t Label; // index into the labels
    float         Bound; // upper bound of the label's distance over the tile
  };

  LabelCandidates() = default;

  /** The index of section k of every label (labelSections[l][k]), listing labels whose
   * distance may reach -reach (mm). */
  LabelCandidates(const std::vector<std::vector<CrossSection>> & labelSections, std::size_t k, double reach)
    : m_Reach(reach)
  {
    const SectionPose & pose = labelSections.front()[k].GetPose();
    m_Tiles = { (pose.Size[0] + Tile - 1) / Tile, (pose.Size[1] + Tile - 1) / Tile };
    const std::size_t               nTiles = m_Tiles[0] * m_Tiles[1];
    std::vector<std::vector<Entry>> lists(nTiles);
    for (std::size_t l = 0; l < labelSections.size(); ++l)
    {
      const CrossSection & s = labelSections[l][k];
      if (s.IsEmpty())
      {
        continue;
      }
      this->AddLabel(s, static_cast<std::uint32_t>(l), lists);
    }
    m_Start.assign(nTiles + 1, 0);
    for (std::size_t t = 0; t < nTiles; ++t)
    {
      m_Start[t + 1] = m_Start[t] + static_cast<std::uint32_t>(lists[t].size());
    }
    m_Entries.reserve(m_Start.back());
    for (const auto & list : lists)
    {
      m_Entries.insert(m_Entries.end(), list.begin(), list.end());
    }
  }

  /** The distance below which an unlisted label lies (mm, positive). */
  double
  GetReach() const
  {
    return m_Reach;
  }

  /** The listed labels of the tile holding continuous pixel coordinates (i, j): [first, last). */
  void
  At(double i, double j, const Entry *& first, const Entry *& last) const
  {
    const std::size_t t = TileOf(i, m_Tiles[0]) + m_Tiles[0] * TileOf(j, m_Tiles[1]);
    first = m_Entries.data() + m_Start[t];
    last = m_Entries.data() + m_Start[t + 1];
  }

private:
  static std::size_t
  TileOf(double u, std::size_t tiles)
  {
    const double t = std::floor(u / static_cast<double>(Tile));
    return t <= 0.0 ? 0 : std::min(tiles - 1, static_cast<std::size_t>(t));
  }

  /** Appends label l to every tile where its bound reaches -Reach. The bound of a tile: the
   * largest box value of the pixels a bilinear sample of the tile can read (the tile grown by a
   * pixel, clamped to the label's box, as Sample clamps), less the far-point rule's distance
   * from the tile to the box. */
  void
  AddLabel(const CrossSection & s, std::uint32_t l, std::vector<std::vector<Entry>> & lists) const
  {
    const auto &  box = s.GetBoxIndex();
    const auto &  size = s.GetBoxSize();
    const auto &  spacing = s.GetPose().Spacing;
    const float * values = s.GetBoxData();
    const double  top = s.GetMaxDistance();
    // Tiles farther from the box than top + Reach cannot reach -Reach.
    std::array<std::size_t, 2> lo, hi;
    for (unsigned int d = 0; d < 2; ++d)
    {
      const double grow = (top + m_Reach) / spacing[d] + 1.0;
      const double first = static_cast<double>(box[d]) - grow;
      const double last = static_cast<double>(box[d] + size[d] - 1) + grow;
      lo[d] = TileOf(first, m_Tiles[d]);
      hi[d] = TileOf(last, m_Tiles[d]) + 1;
    }
    for (std::size_t ty = lo[1]; ty < hi[1]; ++ty)
    {
      for (std::size_t tx = lo[0]; tx < hi[0]; ++tx)
      {
        const std::size_t t[2] = { tx, ty };
        std::size_t       from[2], to[2];
        double            gap2 = 0.0;
        for (unsigned int d = 0; d < 2; ++d)
        {
          // The tile's pixels [t Tile, (t + 1) Tile) in box coordinates, grown by one pixel
          // and clamped to the box; the edge tiles also hold the points beyond the grid.
          const double first = static_cast<double>(t[d] * Tile) - static_cast<double>(box[d]);
          const double last = static_cast<double>((t[d] + 1) * Tile) - static_cast<double>(box[d]);
          const double end = static_cast<double>(size[d] - 1);
          from[d] = static_cast<std::size_t>(std::min(std::max(first - 1.0, 0.0), end));
          to[d] = static_cast<std::size_t>(std::min(std::max(last + 1.0, 0.0), end));
          // The far-point rule subtracts at least the gap between the tile and the box.
          const double gap = std::max({ 0.0, -last, first - end }) * spacing[d];
          gap2 += gap * gap;
        }
        float most = -std::numeric_limits<float>::infinity();
        for (std::size_t y = from[1]; y <= to[1]; ++y)
        {
          const float * row = values + y * size[0];
          most = std::max(most, *std::max_element(row + from[0], row + to[0] + 1));
        }
        const double bound = static_cast<double>(most) - std::sqrt(gap2);
        if (bound >= -m_Reach)
        {
          lists[tx + m_Tiles[0] * ty].push_back({ l, static_cast<float>(bound) });
        }
      }
    }
  }

  double                     m_Reach{ 0.0 };
  std::array<std::size_t, 2> m_Tiles{ { 0, 0 } };
  std::vector<std::uint32_t> m_Start;
  std::vector<Entry>         m_Entries;
};

} // namespace dgi

#endif
