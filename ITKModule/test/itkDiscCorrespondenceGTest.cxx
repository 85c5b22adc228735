// Tests of the region-correspondence stages: maximal discs, disc correspondence (equations
// 1-3), point correspondence (equations 4-7), region alignment, and the disc-guided methods of
// the filter on phantoms with known truth.
#include "itkDiscGuidedInterpolationImageFilter.h"

#include "dgiEvaluation.h"
#include "dgiPhantoms.h"

#include "itkImageDuplicator.h"
#include "itkImageFileReader.h"
#include "itkImageRegionConstIterator.h"
#include "itkImageRegionConstIteratorWithIndex.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace
{
using dgi::CorrespondingDisc;
using dgi::CrossSection;
using dgi::MaximalDisc;
using dgi::SectionPose;
using LabelImage = dgi::phantom::LabelImage;
using Filter = itk::DiscGuidedInterpolationImageFilter<LabelImage>;
using Method = Filter::MethodEnum;
using dgi::phantom::Shape;
constexpr auto Chamfer34 = itk::SignedChamferDistanceImageFilterEnums::Mask::Chamfer34;

SectionPose
Pose(std::size_t nx, std::size_t ny, double z, double spacing = 1.0)
{
  SectionPose p;
  p.Origin = dgi::section_math::MakeVec3(0.0, 0.0, z);
  p.Size = { nx, ny };
  p.Spacing = { spacing, spacing };
  return p;
}

// A section holding discs (centre x, centre y, radius in pixels) and rectangles.
CrossSection
Section(const SectionPose &                        pose,
        const std::vector<std::array<double, 3>> & discs,
        const std::vector<std::array<double, 4>> & boxes = {})
{
  std::vector<unsigned char> mask(pose.Size[0] * pose.Size[1], 0);
  for (std::size_t j = 0; j < pose.Size[1]; ++j)
  {
    for (std::size_t i = 0; i < pose.Size[0]; ++i)
    {
      for (const auto & d : discs)
      {
        if (std::hypot(i - d[0], j - d[1]) <= d[2])
        {
          mask[i + j * pose.Size[0]] = 1;
        }
      }
      for (const auto & b : boxes)
      {
        if (i >= b[0] && i < b[2] && j >= b[1] && j < b[3])
        {
          mask[i + j * pose.Size[0]] = 1;
        }
      }
    }
  }
  return CrossSection(pose, mask, { 0, 0 }, pose.Size, Chamfer34, 1000.0f);
}

std::vector<CorrespondingDisc>
Discs(const CrossSection & s, dgi::MaximalDiscParameters parameters = dgi::MaximalDiscParameters())
{
  std::vector<CorrespondingDisc> out;
  for (const auto & d : dgi::ExtractMaximalDiscs(s, parameters))
  {
    CorrespondingDisc c;
    c.Disc = d;
    out.push_back(c);
  }
  return out;
}

LabelImage::Pointer
Copy(const LabelImage * image)
{
  return dgi::phantom::DeepCopy(image);
}

// Keeps every k-th axial slice of the truth and interpolates; returns the result and the slab
// between the first and last kept slices.
std::pair<LabelImage::Pointer, itk::ImageRegion<3>>
Interpolate(const LabelImage * truth, unsigned int k, Method method, bool curvature = true)
{
  auto sparse = Copy(truth);
  auto kept = dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, k);
  auto filter = Filter::New();
  filter->SetInput(sparse);
  filter->SetMethod(method);
  filter->SetSliceAxis(2);
  filter->SetCurvature(curvature);
  filter->Update();
  return { filter->GetOutput(), dgi::evaluation::Slab(truth, 2, kept.front(), kept.back()) };
}

dgi::evaluation::Scores
Evaluate(const LabelImage *    truth,
         unsigned int          k,
         Method                method,
         LabelImage::PixelType label = 1,
         bool                  curvature = true)
{
  const auto r = Interpolate(truth, k, method, curvature);
  return dgi::evaluation::Compare(r.first.GetPointer(), truth, label, r.second);
}
} // namespace

TEST(MaximalDiscs, OneDiscForADisc)
{
  const auto s = Section(Pose(64, 64, 0), { { 31.0, 32.0, 15.0 } });
  const auto discs = dgi::ExtractMaximalDiscs(s);
  ASSERT_GE(discs.size(), 1u);
  // The largest disc sits at the centre with the radius of the outline (15.5 with the
  // half-pixel zero level), within the 3-4 mask's bound (-5.7% on the diagonals) and half a
  // pixel diagonal of pixelisation.
  EXPECT_NEAR(discs[0].Centre[0], 31.0, 1.0);
  EXPECT_NEAR(discs[0].Centre[1], 32.0, 1.0);
  EXPECT_GE(discs[0].Radius, 15.5 * (1 - 0.0572) - 0.71);
  EXPECT_LE(discs[0].Radius, 15.5 + 0.5);
  EXPECT_TRUE(discs[0].Internal);
  // A convex outline: no external disc (none in the corners either), few internal ones.
  for (const auto & d : discs)
  {
    EXPECT_TRUE(d.Internal) << d.Centre[0] << " " << d.Centre[1] << " r " << d.Radius;
  }
  EXPECT_LE(discs.size(), 10u);
}

TEST(MaximalDiscs, ChainAlongABarAndExternalDiscsInAGap)
{
  // A bar 40 x 8: a chain of discs of radius about 4 along its axis.
  const auto  bar = dgi::ExtractMaximalDiscs(Section(Pose(64, 32, 0), {}, { { 10, 12, 50, 20 } }));
  std::size_t internal = 0;
  for (const auto & d : bar)
  {
    internal += d.Internal;
    if (d.Internal && d.Radius > 2.0)
    {
      EXPECT_NEAR(d.Centre[1], 15.5, 1.0);
      EXPECT_NEAR(d.Radius, 4.0, 0.8);
    }
  }
  EXPECT_GE(internal, 4u);
  EXPECT_LE(internal, 16u);
  // Two blobs side by side with a 6-pixel gap at its narrowest: external discs on the gap's
  // midline, the narrowest (radius about 3) at the blobs' level, wider ones above and below.
  const auto pair = dgi::ExtractMaximalDiscs(Section(Pose(64, 48, 0), { { 20, 24, 10 }, { 46, 24, 10 } }));
  double     narrowest = 1e9, narrowestY = 0;
  for (const auto & d : pair)
  {
    if (!d.Internal)
    {
      EXPECT_NEAR(d.Centre[0], 33.0, 2.0);
      if (d.Radius < narrowest)
      {
        narrowest = d.Radius;
        narrowestY = d.Centre[1];
      }
    }
  }
  EXPECT_NEAR(narrowest, 3.0, 1.0);
  EXPECT_NEAR(narrowestY, 24.0, 3.0);
}

TEST(MaximalDiscs, TensOfDiscsOnRealSlices)
{
  // Every slice of the thin skull: tens of discs, not hundreds (notes, lesson 7).
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(DGI_TEST_DATA_DIR "/headsq_bone_thr1250_lcc.nii.gz");
  reader->Update();
  const LabelImage * skull = reader->GetOutput();
  std::size_t        total = 0, slices = 0, most = 0;
  for (itk::IndexValueType z = 10; z < 90; z += 10)
  {
    const auto mask = dgi::ExtractSliceMask(skull, 2, z, [](unsigned char v) { return v != 0; });
    const auto pose = dgi::MakeSlicePose(skull, 2, z);
    const auto n = dgi::ExtractMaximalDiscs(CrossSection(pose, mask, { 0, 0 }, pose.Size, Chamfer34, 1000.0f)).size();
    total += n;
    most = std::max(most, n);
    ++slices;
  }
  EXPECT_GE(total / slices, 5u);
  EXPECT_LE(most, 150u);
}

TEST(DiscCorrespondence, TranslatedDiscGivesTheTranslation)
{
  // Equations 1-3 on one disc per plane: e_a = chamfer(l) - |r_a - d_b| = 0, so the disc
  // corresponds, and c_a is l_ab itself; c_b is its opposite.
  const auto                     a = Section(Pose(64, 64, 0.0, 0.5), { { 30, 32, 10 } });
  const auto                     b = Section(Pose(64, 64, 4.0, 0.5), { { 34, 32, 10 } });
  const dgi::SectionPairGeometry geometry(a.GetPose(), b.GetPose());
  auto                           da = Discs(a);
  auto                           db = Discs(b);
  dgi::ComputeDiscCorrespondences(geometry, a, b, da, db);
  ASSERT_TRUE(da[0].Corresponds);
  EXPECT_NEAR(da[0].Vector[0], 2.0, 1e-9); // 4 pixels of 0.5 mm
  EXPECT_NEAR(da[0].Vector[1], 0.0, 1e-9);
  EXPECT_NEAR(da[0].Vector[2], 0.0, 1e-9);
  EXPECT_NEAR(db[0].Vector[0], -2.0, 1e-9);
}

TEST(DiscCorrespondence, IdenticalSectionsGiveZeroCorrespondence)
{
  const auto shape = std::vector<std::array<double, 3>>{ { 20, 20, 8 }, { 40, 26, 6 } };
  const auto a = Section(Pose(64, 48, 0.0), shape, { { 14, 30, 46, 36 } });
  const auto b = Section(Pose(64, 48, 3.0), shape, { { 14, 30, 46, 36 } });
  auto pair = dgi::BuildPairCorrespondence(a, b, Discs(a), Discs(b), dgi::CorrespondenceFieldKind::PointCorrespondence);
  for (const auto & d : pair.DiscsA)
  {
    if (d.Corresponds)
    {
      EXPECT_LT(std::sqrt(d.Vector * d.Vector), 0.5) << d.Disc.Centre[0] << "," << d.Disc.Centre[1];
    }
  }
  // Where the point field matters (inside and on the contour) it is (nearly) zero.
  for (std::size_t j = 0; j < 48; ++j)
  {
    for (std::size_t i = 0; i < 64; ++i)
    {
      if (a.Sample(i, j) > -1.0)
      {
        const auto v = pair.OnA.Sample(i, j);
        ASSERT_LT(std::sqrt(v * v), 0.5) << i << "," << j;
      }
    }
  }
}

TEST(DiscCorrespondence, ConverseErrorCutsOffACoveredPair)
{
  // Paper figure 6: disc b1 on plane B lies over the left part of a large disc a on plane A and
  // corresponds with it (e_a = e_b = 0). A second contour b2 near a's centre changes d_a, the
  // field of B at a's projected centre: e_b = chamfer(l) - |r_b - d_a| = 7 - |3 - 2| = 6 > r_b,
  // so a and b1 no longer correspond, while e_a is unchanged.
  const auto                     a = Section(Pose(80, 40, 0.0), { { 40, 20, 10 } });
  const auto                     b1 = Section(Pose(80, 40, 3.0), { { 33, 20, 2.5 } });
  const auto                     b12 = Section(Pose(80, 40, 3.0), { { 33, 20, 2.5 }, { 41, 20, 2.5 } });
  const dgi::SectionPairGeometry g(a.GetPose(), b1.GetPose());
  dgi::MaximalDiscParameters     internalOnly;
  internalOnly.External = false;
  auto da1 = Discs(a, internalOnly), db1 = Discs(b1, internalOnly);
  dgi::ComputeDiscCorrespondences(g, a, b1, da1, db1);
  ASSERT_EQ(da1.size(), 1u);
  ASSERT_EQ(db1.size(), 1u);
  EXPECT_TRUE(db1[0].Corresponds);
  EXPECT_NEAR(db1[0].Vector[0], 7.0, 1e-9); // from b1 to a
  auto da2 = Discs(a, internalOnly), db2 = Discs(b12, internalOnly);
  dgi::ComputeDiscCorrespondences(g, a, b12, da2, db2);
  ASSERT_EQ(db2.size(), 2u);
  const auto & left = db2[0].Disc.Centre[0] < db2[1].Disc.Centre[0] ? db2[0] : db2[1];
  const auto & right = db2[0].Disc.Centre[0] < db2[1].Disc.Centre[0] ? db2[1] : db2[0];
  EXPECT_FALSE(left.Corresponds);
  EXPECT_TRUE(right.Corresponds);
  EXPECT_NEAR(da2[0].Vector[0], 1.0, 1e-9); // a now corresponds with b2 alone
}

TEST(PointCorrespondence, LimitsOfEquation4)
{
  // One internal disc with vector (1, 0, 0) and one external disc with vector (0, 1, 0).
  const dgi::ChamferMetric<2>    metric(Chamfer34, { 1.0, 1.0 });
  std::vector<CorrespondingDisc> discs(2);
  discs[0].Disc = MaximalDisc{ { 10.0, 10.0 }, 5.0, true };
  discs[0].Vector = dgi::section_math::MakeVec3(1.0, 0.0, 0.0);
  discs[0].Corresponds = true;
  discs[1].Disc = MaximalDisc{ { 30.0, 10.0 }, 5.0, false };
  discs[1].Vector = dgi::section_math::MakeVec3(0.0, 1.0, 0.0);
  discs[1].Corresponds = true;
  const double mu = 1.0;
  // On the contour (d_p = 0): both means weigh 1/2.
  auto c = dgi::PointCorrespondence(discs, metric, mu, 20.0, 10.0, 0.0);
  EXPECT_NEAR(c[0], 0.5, 1e-12);
  EXPECT_NEAR(c[1], 0.5, 1e-12);
  // At the internal disc's centre (d_p = r, l_int = 0): internal weight 1... up to the far
  // external disc's share of l_int (zero here: only one internal disc).
  c = dgi::PointCorrespondence(discs, metric, mu, 10.0, 10.0, 5.0);
  EXPECT_NEAR(c[0], 1.0, 1e-12);
  EXPECT_NEAR(c[1], 0.0, 1e-12);
  // At the external disc's centre (d_p = -r, l_ext = 0): external weight 1.
  c = dgi::PointCorrespondence(discs, metric, mu, 30.0, 10.0, -5.0);
  EXPECT_NEAR(c[0], 0.0, 1e-12);
  EXPECT_NEAR(c[1], 1.0, 1e-12);
  // Inside, the internal weight (l_int + 2 d) / (2 (l_int + d)) rises from 1/2 towards 1.
  c = dgi::PointCorrespondence(discs, metric, mu, 12.0, 10.0, 3.0);
  EXPECT_GT(c[0], 0.5);
  EXPECT_LT(c[0], 1.0);
  EXPECT_NEAR(c[0] + c[1], 1.0, 1e-12);
  // Far outside, the external weight tends to 1 (l_ext bounded, d_p -> -infinity).
  c = dgi::PointCorrespondence(discs, metric, mu, 30.0, 10.0, -500.0);
  EXPECT_GT(c[1], 0.99);
  // No external disc in correspondence: the internal mean (first case of equation 4).
  discs[1].Corresponds = false;
  c = dgi::PointCorrespondence(discs, metric, mu, 25.0, 30.0, -7.0);
  EXPECT_NEAR(c[0], 1.0, 1e-12);
  EXPECT_NEAR(c[1], 0.0, 1e-12);
  // No disc in correspondence at all: zero.
  discs[0].Corresponds = false;
  c = dgi::PointCorrespondence(discs, metric, mu, 25.0, 30.0, -7.0);
  EXPECT_EQ(c[0], 0.0);
}


TEST(PointCorrespondence, RowsAgreeWithThePixelByPixelSums)
{
  // The row evaluation (vectorised, single precision) against equations 4-7 pixel by pixel
  // (double): hundreds of random discs, internal and external, some without correspondence, on
  // an anisotropic grid; pixels inside, on and outside the contour.
  std::mt19937                           random(7);
  std::uniform_real_distribution<double> coordinate(0.0, 200.0), radius(0.5, 12.0), vector(-20.0, 20.0);
  for (const std::array<double, 2> spacing : { std::array<double, 2>{ 1.0, 1.0 }, std::array<double, 2>{ 0.34, 0.9 } })
  {
    const dgi::ChamferMetric<2>    metric(Chamfer34, spacing);
    const double                   mu = std::pow(std::min(spacing[0], spacing[1]), 2);
    std::vector<CorrespondingDisc> discs(400);
    for (std::size_t k = 0; k < discs.size(); ++k)
    {
      discs[k].Disc = MaximalDisc{ { coordinate(random), coordinate(random) }, radius(random), k % 3 != 0 };
      discs[k].Vector = dgi::section_math::MakeVec3(vector(random), vector(random), vector(random));
      discs[k].Corresponds = k % 7 != 0;
    }
    dgi::PointCorrespondenceRows rows(discs, metric, mu);
    std::vector<double>          is, dp;
    for (std::size_t i = 0; i < 200; i += 3)
    {
      is.push_back(static_cast<double>(i));
      dp.push_back(i % 9 == 0 ? 0.0 : std::fmod(static_cast<double>(i) * 0.37, 30.0) - 15.0); // mm, -15..15
    }
    std::vector<dgi::section_math::Vec3> out(is.size());
    for (const double j : { 0.0, 57.0, 133.0 })
    {
      rows.Evaluate(is.data(), j, dp.data(), is.size(), out.data());
      for (std::size_t p = 0; p < is.size(); ++p)
      {
        const auto expected = dgi::PointCorrespondence(discs, metric, mu, is[p], j, dp[p]);
        for (unsigned int c = 0; c < 3; ++c)
        {
          EXPECT_NEAR(out[p][c], expected[c], 1e-4) << "pixel " << is[p] << ", " << j << " component " << c;
        }
      }
    }
    // The three rows at once (as a band's run of rows), inside pixels first: the same values
    // as row by row, bit for bit.
    std::vector<double> runI, runJ, runD;
    std::size_t         insideCount = 0;
    for (const bool insidePart : { true, false })
    {
      for (const double j : { 0.0, 57.0, 133.0 })
      {
        for (std::size_t p = 0; p < is.size(); ++p)
        {
          if ((dp[p] > 0.0) == insidePart)
          {
            runI.push_back(is[p]);
            runJ.push_back(j);
            runD.push_back(dp[p]);
          }
        }
      }
      if (insidePart)
      {
        insideCount = runI.size();
      }
    }
    ASSERT_GT(insideCount, 0u);
    ASSERT_LT(insideCount, runD.size());
    std::vector<dgi::section_math::Vec3> run(runI.size());
    rows.EvaluatePartitioned(runI.data(), runJ.data(), runD.data(), insideCount, runI.size(), run.data());
    for (std::size_t q = 0; q < runI.size(); ++q)
    {
      const double                         i = runI[q], d = runD[q];
      std::vector<dgi::section_math::Vec3> single(1);
      rows.Evaluate(&i, runJ[q], &d, 1, single.data());
      for (unsigned int c = 0; c < 3; ++c)
      {
        ASSERT_EQ(run[q][c], single[0][c]) << "pixel " << i << ", " << runJ[q] << " component " << c;
      }
    }
  }
}

TEST(PointCorrespondence, TheBandTestAgreesWithItsExactForm)
{
  // BandBound::CanBeInside skips the exact test (a division) far below zero: the same answers
  // as the exact test, max over t in [0, 1] of (1 - t) a + t b + t (1 - t) Slack >= 0, with a
  // and b the two distances raised by the margin, on random values and on values near the
  // edge of the shortcut.
  std::mt19937                           random(11);
  std::uniform_real_distribution<double> value(-40.0, 5.0), slack(0.0, 30.0), unit(0.0, 1.0);
  std::size_t                            inside = 0, outside = 0;
  for (int n = 0; n < 200000; ++n)
  {
    const dgi::correspondence_detail::BandBound bound{ n % 10 == 0 ? 0.0 : slack(random), n % 3 == 0 ? 0.0 : 2.0 };
    double                                      dSelf = value(random), dOther = value(random);
    if (n % 2 == 0 && bound.Slack > 0.0)
    {
      // max(a, b) + Slack / 4 close to zero.
      const double a = -unit(random) * bound.Slack / 4.0;
      dSelf = a - bound.Margin - 1e-12 * unit(random);
      dOther = a - bound.Margin - unit(random) * 1e-3;
    }
    const double a = dSelf + bound.Margin, b = dOther + bound.Margin;
    bool         expected = a >= 0.0 || b >= 0.0;
    if (!expected && bound.Slack > 0.0)
    {
      const double t = std::min(1.0, std::max(0.0, 0.5 + (b - a) / (2.0 * bound.Slack)));
      expected = (1.0 - t) * a + t * b + t * (1.0 - t) * bound.Slack >= 0.0;
    }
    ASSERT_EQ(bound.CanBeInside(dSelf, dOther), expected) << dSelf << ", " << dOther << ", " << bound.Slack;
    (expected ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 10000u);
  EXPECT_GT(outside, 10000u);
}
TEST(PointCorrespondence, ZeroCorrespondenceIsShapeBasedBitForBit)
{
  // The same sections with and without an all-zero correspondence field: identical distances.
  std::vector<SectionPose>   poses{ Pose(40, 40, 0.0), Pose(40, 40, 5.0) };
  std::vector<CrossSection>  sections{ Section(poses[0], { { 15, 20, 7 } }), Section(poses[1], { { 24, 18, 9 } }) };
  const dgi::SectionSequence sequence(poses);
  std::vector<dgi::PairCorrespondence> zero(1);
  zero[0].OnA = dgi::CorrespondenceField({ 0, 0 }, { 40, 40 });
  zero[0].OnB = dgi::CorrespondenceField({ 0, 0 }, { 40, 40 });
  dgi::InterpolationGuidance guidance;
  guidance.Correspondence = &zero;
  const dgi::InterpolatedLabelFunction<unsigned char> plain(&sequence, &sections, { 1 }, nullptr);
  const dgi::InterpolatedLabelFunction<unsigned char> guided(&sequence, &sections, { 1 }, nullptr, guidance);
  std::mt19937                                        rng(1);
  std::uniform_real_distribution<double>              u(0.0, 40.0), z(0.0, 5.0);
  for (int n = 0; n < 20000; ++n)
  {
    const dgi::section_math::Vec3 x = dgi::section_math::MakeVec3(u(rng), u(rng), z(rng));
    dgi::SectionSequence::Ray     r1, r2;
    const double                  d1 = plain.UnionDistance(x, r1);
    const double                  d2 = guided.UnionDistance(x, r2);
    ASSERT_EQ(d1, d2);
  }
}

namespace
{
// A 60x50 section of 0.4 x 1.3 mm pixels holding two objects: an ellipse and a bar.
SectionPose
AnisotropicPose()
{
  SectionPose pose = Pose(60, 50, 0.0);
  pose.Spacing = { 0.4, 1.3 };
  return pose;
}
std::vector<unsigned char>
EllipseAndBarMask(const SectionPose & pose)
{
  std::vector<unsigned char> mask(pose.Size[0] * pose.Size[1], 0);
  for (std::size_t j = 0; j < pose.Size[1]; ++j)
  {
    for (std::size_t i = 0; i < pose.Size[0]; ++i)
    {
      mask[i + j * pose.Size[0]] =
        (std::hypot(i - 20.0, (j - 25.0) * 3.0) < 12.0 || (i > 40 && i < 44 && j > 5)) ? 1 : 0;
    }
  }
  return mask;
}
} // namespace

TEST(CrossSection, LipschitzBoundHolds)
{
  // |D(p) - D(q)| <= L |p - q| for points inside, between pixels and beyond the box (the
  // far-point rule), on an anisotropic crop with two objects.
  const SectionPose                pose = AnisotropicPose();
  const std::vector<unsigned char> mask = EllipseAndBarMask(pose);
  const CrossSection               section(pose, mask, { 5, 3 }, { 45, 44 }, Chamfer34, 1000.0f);
  const double                     bound = section.GetLipschitzBound();
  EXPECT_GE(bound, 1.0);
  EXPECT_LT(bound, 2.5);
  std::mt19937                           rng(3);
  std::uniform_real_distribution<double> u(-20.0, 80.0), step(-3.0, 3.0);
  for (int n = 0; n < 200000; ++n)
  {
    const double i = u(rng), j = u(rng), di = step(rng), dj = step(rng);
    const double change = std::abs(section.Sample(i + di, j + dj) - section.Sample(i, j));
    const double length = std::hypot(di * pose.Spacing[0], dj * pose.Spacing[1]);
    ASSERT_LE(change, bound * length + 1e-9) << "at " << i << ", " << j;
  }
}

TEST(CrossSection, CornerContactsLieJustOutside)
{
  // A diagonal step (pixels (10, 10) and (11, 11)): the two free pixels of its 2x2 block lie
  // just below zero, so the section keeps its pixels (the same inside test) while the bilinear
  // field along the step stays inside; an occupied pixel (another label) keeps the plain
  // chamfer value, and so does a pixel that only borders the step.
  const SectionPose          pose = Pose(24, 24, 0.0);
  std::vector<unsigned char> mask(24 * 24, 0);
  mask[10 + 10 * 24] = 1;
  mask[11 + 11 * 24] = 1;
  const CrossSection free(pose, mask, { 0, 0 }, pose.Size, Chamfer34, 1000.0f);
  mask[11 + 10 * 24] = CrossSection::Occupied;
  const CrossSection occupied(pose, mask, { 0, 0 }, pose.Size, Chamfer34, 1000.0f);
  const double       contact = -CrossSection::CornerContactPixels * pose.Spacing[0];
  EXPECT_FLOAT_EQ(free.SampleAtPixel(11, 10), contact);
  EXPECT_FLOAT_EQ(free.SampleAtPixel(10, 11), contact);
  EXPECT_LT(free.SampleAtPixel(11, 10), 0.0);
  EXPECT_FLOAT_EQ(free.SampleAtPixel(9, 10), -0.5 * pose.Spacing[0]);
  EXPECT_FLOAT_EQ(free.SampleAtPixel(10, 10), 0.5 * pose.Spacing[0]);
  EXPECT_GT(free.Sample(10.5, 10.5), 0.0); // the middle of the step
  EXPECT_FLOAT_EQ(occupied.SampleAtPixel(11, 10), -0.5 * pose.Spacing[0]);
  EXPECT_FLOAT_EQ(occupied.SampleAtPixel(10, 11), contact);
}

TEST(CrossSection, FromItsBoxAloneEqualsFromTheWholeMask)
{
  // OfBox (the label sections: only the box's mask is built) and the constructor on the whole
  // grid's mask give the same field, maximum and Lipschitz bound, bit for bit.
  const SectionPose                pose = AnisotropicPose();
  const std::vector<unsigned char> mask = EllipseAndBarMask(pose);
  const std::array<std::size_t, 2> lo{ 5, 3 }, size{ 45, 44 };
  std::vector<unsigned char>       box(size[0] * size[1]);
  for (std::size_t j = 0; j < size[1]; ++j)
  {
    for (std::size_t i = 0; i < size[0]; ++i)
    {
      box[i + j * size[0]] = mask[(i + lo[0]) + (j + lo[1]) * pose.Size[0]];
    }
  }
  const CrossSection whole(pose, mask, lo, size, Chamfer34, 1000.0f);
  const CrossSection ofBox = CrossSection::OfBox(pose, box, lo, size, Chamfer34, 1000.0f);
  EXPECT_EQ(ofBox.GetMaxDistance(), whole.GetMaxDistance());
  EXPECT_EQ(ofBox.GetLipschitzBound(), whole.GetLipschitzBound());
  for (std::size_t j = 0; j < pose.Size[1]; ++j)
  {
    for (std::size_t i = 0; i < pose.Size[0]; ++i)
    {
      ASSERT_EQ(ofBox.SampleAtPixel(i, j), whole.SampleAtPixel(i, j)) << "at pixel " << i << ", " << j;
    }
  }
}

TEST(CrossSection, DirectReadsEqualSampleBitForBit)
{
  // SampleAtPixel and SampleOnPixel read the box directly where they can; everywhere they
  // must give Sample's value, bit for bit (shape-based interpolation and the outside test
  // rely on it): on every pixel inside, at and beyond the box's edges (far-point rule), at
  // fractional coordinates, and on an empty section.
  const SectionPose                pose = AnisotropicPose();
  const std::vector<unsigned char> mask = EllipseAndBarMask(pose);
  const CrossSection               cropped(pose, mask, { 5, 3 }, { 45, 44 }, Chamfer34, 1000.0f);
  const CrossSection               whole(pose, mask, { 0, 0 }, pose.Size, Chamfer34, 1000.0f);
  const CrossSection               empty = CrossSection::Empty(pose, 1000.0f);
  for (const CrossSection * s : { &cropped, &whole, &empty })
  {
    for (std::size_t j = 0; j < pose.Size[1]; ++j)
    {
      for (std::size_t i = 0; i < pose.Size[0]; ++i)
      {
        const double x = static_cast<double>(i), y = static_cast<double>(j);
        const double expected = s->Sample(x, y);
        ASSERT_EQ(s->SampleAtPixel(i, j), expected) << "at pixel " << i << ", " << j;
        ASSERT_EQ(s->SampleOnPixel(x, y), expected) << "at pixel " << i << ", " << j;
      }
    }
    std::mt19937                           rng(5);
    std::uniform_real_distribution<double> u(-10.0, 70.0);
    std::uniform_int_distribution<int>     n(-10, 70);
    for (int k = 0; k < 20000; ++k)
    {
      // Fractional, integral and mixed coordinates, inside and outside the box and the grid.
      const double x = k % 3 == 0 ? u(rng) : static_cast<double>(n(rng));
      const double y = k % 3 == 1 ? u(rng) : static_cast<double>(n(rng));
      ASSERT_EQ(s->SampleOnPixel(x, y), s->Sample(x, y)) << "at " << x << ", " << y;
    }
  }
}

// Two 80x40 sections 8 mm apart, each a disc (x, y, radius) and a bar (x0, y0, x1, y1), and
// the point correspondence of the pair.
struct DiscAndBarPair
{
  DiscAndBarPair(const std::array<double, 3> & discA,
                 const std::array<double, 4> & barA,
                 const std::array<double, 3> & discB,
                 const std::array<double, 4> & barB)
    : Poses{ Pose(80, 40, 0.0), Pose(80, 40, 8.0) }
    , Sections{ Section(Poses[0], { discA }, { barA }), Section(Poses[1], { discB }, { barB }) }
    , Sequence(Poses)
    , Pairs(1)
  {
    Pairs[0] = dgi::BuildPairCorrespondence(Sections[0],
                                            Sections[1],
                                            Discs(Sections[0]),
                                            Discs(Sections[1]),
                                            dgi::CorrespondenceFieldKind::PointCorrespondence);
  }

  std::vector<SectionPose>             Poses;
  std::vector<CrossSection>            Sections;
  dgi::SectionSequence                 Sequence;
  std::vector<dgi::PairCorrespondence> Pairs;
};

TEST(PointCorrespondence, RowsSkipOnlyWhatIsOutside)
{
  // Rows skip the correspondence where the point is outside whatever it moves the samples to;
  // the labels equal those of the point-by-point evaluation, which never skips, on a pair whose
  // disc has moved 7 pixels and whose bar 2.
  DiscAndBarPair pair({ 18, 20, 8 }, { 50, 5, 70, 12 }, { 25, 21, 8 }, { 52, 6, 72, 13 });
  ASSERT_GT(pair.Pairs[0].Reach, 3.0);
  dgi::InterpolationGuidance guidance;
  guidance.Correspondence = &pair.Pairs;
  const dgi::InterpolatedLabelFunction<unsigned char> function(
    &pair.Sequence, &pair.Sections, { 1 }, nullptr, guidance);
  std::size_t inside = 0;
  for (double z = 0.5; z < 8.0; z += 0.5)
  {
    for (double y = 0.0; y < 40.0; y += 1.0)
    {
      std::vector<unsigned char> row(80, 7);
      function.EvaluateRow(dgi::section_math::MakeVec3(0.0, y, z),
                           dgi::section_math::MakeVec3(1.0, 0.0, 0.0),
                           row.size(),
                           row.data(),
                           [](std::size_t) { return false; });
      for (std::size_t i = 0; i < row.size(); ++i)
      {
        double d;
        ASSERT_EQ(row[i], function.Evaluate(dgi::section_math::MakeVec3(static_cast<double>(i), y, z), d))
          << i << ", " << y << ", " << z;
        inside += row[i] != 0;
      }
    }
  }
  EXPECT_GT(inside, 1000u);
}

TEST(PointCorrespondence, RowsJumpOnlyOverPointsOutside)
{
  // A row's points far outside let it jump ahead by the margin over the sections' Lipschitz
  // bound: the labels still equal the point-by-point evaluation's, with the correspondence and
  // shape-based, on rows that start far from the objects, step by a fraction of a pixel and
  // graze the disc and the bar.
  DiscAndBarPair             pair({ 18, 20, 8 }, { 50, 5, 70, 12 }, { 25, 21, 8 }, { 52, 6, 72, 13 });
  dgi::InterpolationGuidance guided;
  guided.Correspondence = &pair.Pairs;
  for (const auto & guidance : { guided, dgi::InterpolationGuidance() })
  {
    const dgi::InterpolatedLabelFunction<unsigned char> function(
      &pair.Sequence, &pair.Sections, { 1 }, nullptr, guidance);
    std::size_t inside = 0;
    for (double z = 0.25; z < 8.0; z += 0.75)
    {
      for (double y = -6.3; y < 46.0; y += 0.7)
      {
        std::vector<unsigned char> row(400, 7);
        const auto                 x0 = dgi::section_math::MakeVec3(-30.1, y, z);
        const auto                 dx = dgi::section_math::MakeVec3(0.37, 0.0, 0.0);
        function.EvaluateRow(x0, dx, row.size(), row.data(), [](std::size_t) { return false; });
        for (std::size_t i = 0; i < row.size(); ++i)
        {
          double d;
          ASSERT_EQ(row[i], function.Evaluate(x0 + dx * static_cast<double>(i), d))
            << i << ", " << y << ", " << z << (guidance.Correspondence ? " (guided)" : " (shape-based)");
          inside += row[i] != 0;
        }
      }
    }
    EXPECT_GT(inside, 3000u);
  }
}

TEST(PointCorrespondence, TheBandHoldsEveryPointThatCanBeInside)
{
  // The fields are filled only on the band, where a ray can be inside at some t; filled over
  // the whole of both sections instead, every point of the pair keeps its label and the sign
  // of its distance. A disc that moves 12 pixels and shrinks, and a bar that grows.
  DiscAndBarPair                       pair({ 18, 20, 8 }, { 50, 5, 70, 12 }, { 30, 21, 5 }, { 46, 4, 76, 18 });
  const auto &                         poses = pair.Poses;
  const auto &                         sections = pair.Sections;
  const auto &                         sequence = pair.Sequence;
  std::vector<dgi::PairCorrespondence> banded = pair.Pairs;
  ASSERT_GT(banded[0].Reach, 3.0);
  std::vector<dgi::PairCorrespondence>        whole = banded;
  const dgi::section_math::Vec3               direction = poses[0].Normal + poses[1].Normal;
  const dgi::ChamferMetric<2>                 metric(Chamfer34, poses[0].Spacing);
  const dgi::correspondence_detail::BandBound everywhere{ 0.0, 1.0e9 };
  whole[0].OnA = dgi::correspondence_detail::FillBandWithPointCorrespondence(
    poses[0], poses[1], direction, sections[0], sections[1], everywhere, banded[0].DiscsA, metric, 1.0);
  whole[0].OnB = dgi::correspondence_detail::FillBandWithPointCorrespondence(
    poses[1], poses[0], direction, sections[1], sections[0], everywhere, banded[0].DiscsB, metric, 1.0);
  whole[0].Reach = 0.5 * (whole[0].OnA.GetMaximumLength() + whole[0].OnB.GetMaximumLength());
  // The band leaves out much of the sections, and the fields agree on it.
  std::size_t outsideBand = 0;
  for (std::size_t j = 0; j < 40; ++j)
  {
    for (std::size_t i = 0; i < 80; ++i)
    {
      const auto b = banded[0].OnA.Sample(static_cast<double>(i), static_cast<double>(j));
      const auto w = whole[0].OnA.Sample(static_cast<double>(i), static_cast<double>(j));
      if (b[0] == 0.0 && b[1] == 0.0 && (w[0] != 0.0 || w[1] != 0.0))
      {
        ++outsideBand;
      }
      else
      {
        ASSERT_NEAR(b[0], w[0], 1e-9) << i << ", " << j;
        ASSERT_NEAR(b[1], w[1], 1e-9) << i << ", " << j;
      }
    }
  }
  EXPECT_GT(outsideBand, 800u);
  dgi::InterpolationGuidance bandedGuidance, wholeGuidance;
  bandedGuidance.Correspondence = &banded;
  wholeGuidance.Correspondence = &whole;
  const dgi::InterpolatedLabelFunction<unsigned char> bandedFunction(
    &sequence, &sections, { 1 }, nullptr, bandedGuidance);
  const dgi::InterpolatedLabelFunction<unsigned char> wholeFunction(
    &sequence, &sections, { 1 }, nullptr, wholeGuidance);
  std::size_t inside = 0;
  for (double z = 0.25; z < 8.0; z += 0.25)
  {
    for (double y = -0.5; y < 40.0; y += 0.75)
    {
      for (double x = -0.5; x < 80.0; x += 0.75)
      {
        double     db, dw;
        const auto lb = bandedFunction.Evaluate(dgi::section_math::MakeVec3(x, y, z), db);
        const auto lw = wholeFunction.Evaluate(dgi::section_math::MakeVec3(x, y, z), dw);
        ASSERT_EQ(lb, lw) << x << ", " << y << ", " << z;
        ASSERT_EQ(db >= 0.0, dw >= 0.0) << x << ", " << y << ", " << z;
        inside += lb != 0;
      }
    }
  }
  EXPECT_GT(inside, 10000u);
}

TEST(RegionAlignment, MatchesShiftedTubeSectionsButNotABranching)
{
  // An ellipse moved by 22 pixels (a thin tube at 70 degrees): matched, translation 22.
  const SectionPose          pa = Pose(96, 40, 0.0), pb = Pose(96, 40, 8.0);
  std::vector<unsigned char> ma(96 * 40, 0), mb(96 * 40, 0), mc(96 * 40, 0);
  for (std::size_t j = 0; j < 40; ++j)
  {
    for (std::size_t i = 0; i < 96; ++i)
    {
      ma[i + j * 96] = std::pow((i - 30.0) / 9.0, 2) + std::pow((j - 20.0) / 3.0, 2) <= 1.0;
      mb[i + j * 96] = std::pow((i - 52.0) / 9.0, 2) + std::pow((j - 20.0) / 3.0, 2) <= 1.0;
      mc[i + j * 96] = std::pow((i - 20.0) / 4.0, 2) + std::pow((j - 20.0) / 4.0, 2) <= 1.0 ||
                       std::pow((i - 40.0) / 4.0, 2) + std::pow((j - 20.0) / 4.0, 2) <= 1.0;
    }
  }
  const CrossSection a(pa, ma, { 0, 0 }, pa.Size, Chamfer34, 1000.0f);
  const CrossSection b(pb, mb, { 0, 0 }, pb.Size, Chamfer34, 1000.0f);
  const CrossSection c(pb, mc, { 0, 0 }, pb.Size, Chamfer34, 1000.0f);
  const auto         m = dgi::MatchRegions(a, dgi::FindSectionRegions(a), b, dgi::FindSectionRegions(b));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].Translation[0], 22.0, 0.5);
  EXPECT_NEAR(m[0].Translation[1], 0.0, 0.5);
  // One region facing two alike at the same distance (a branching): no prior.
  const CrossSection trunk = Section(pa, { { 30, 20, 5 } });
  EXPECT_TRUE(dgi::MatchRegions(trunk, dgi::FindSectionRegions(trunk), c, dgi::FindSectionRegions(c)).empty());
}

TEST(RegionAlignment, TwoTubesMovedByHalfTheirSpacingPairUp)
{
  // Two tubes side by side, 20 pixels apart, both moved by 10 pixels between the sections: the
  // inner tube of each section lies as near to both tubes of the other, and only the outer
  // ones' unambiguous claims settle it. Both pairs get the translation of 10 pixels; unsettled,
  // the inner tubes kept no prior and the interpolation bridged the two tubes.
  const SectionPose  pa = Pose(96, 40, 0.0), pb = Pose(96, 40, 12.0);
  const CrossSection a = Section(pa, { { 20, 20, 5 }, { 40, 20, 5 } });
  const CrossSection b = Section(pb, { { 30, 20, 5 }, { 50, 20, 5 } });
  const auto         regionsA = dgi::FindSectionRegions(a);
  const auto         regionsB = dgi::FindSectionRegions(b);
  ASSERT_EQ(regionsA.Regions.size(), 2u);
  ASSERT_EQ(regionsB.Regions.size(), 2u);
  const auto m = dgi::MatchRegions(a, regionsA, b, regionsB);
  ASSERT_EQ(m.size(), 2u);
  for (const auto & match : m)
  {
    EXPECT_NEAR(regionsB.Regions[match.RegionB].Centroid[0] - regionsA.Regions[match.RegionA].Centroid[0], 10.0, 0.5);
    EXPECT_NEAR(match.Translation[0], 10.0, 0.5);
    EXPECT_NEAR(match.Translation[1], 0.0, 0.5);
  }
  // A third tube on B beyond the outer one: each tube of A faces two of B at the same distance,
  // no claim of A settles either tie, and no pair gets a prior.
  const CrossSection c = Section(pb, { { 10, 20, 5 }, { 30, 20, 5 }, { 50, 20, 5 } });
  EXPECT_TRUE(dgi::MatchRegions(a, regionsA, c, dgi::FindSectionRegions(c)).empty());
}

TEST(RegionAlignment, LooseIslandsAreSmallThinAndAlone)
{
  // A disc that moves by 2 pixels and, on A only, a 2 x 2 island beside it: the island is
  // loose (thin, small, outside B's object as it lies, unmatched), and Near holds on it and
  // within 2 pixels of it (Chebyshev), on A's side only.
  const SectionPose pa = Pose(64, 48, 0.0), pb = Pose(64, 48, 6.0);
  const auto        b = Section(pb, { { 22, 20, 6 } });
  const auto        regionsB = dgi::FindSectionRegions(b);
  auto              islands = [&](const CrossSection & a, const std::vector<dgi::RegionMatch> & matches = {}) {
    return dgi::LooseIslands(a, dgi::FindSectionRegions(a), b, regionsB, matches, 1.0, 16, 2);
  };
  const auto a = Section(pa, { { 20, 20, 6 } }, { { 40, 20, 42, 22 } });
  const auto regionsA = dgi::FindSectionRegions(a);
  ASSERT_EQ(regionsA.Regions.size(), 2u);
  const auto loose = islands(a);
  EXPECT_EQ(loose.Count(0), 1u);
  EXPECT_EQ(loose.Count(1), 0u);
  const double far = -100.0;
  EXPECT_TRUE(loose.Near(40, 20, far, far));
  EXPECT_TRUE(loose.Near(43, 23, far, far));
  EXPECT_FALSE(loose.Near(44, 20, far, far));
  EXPECT_FALSE(loose.Near(20, 20, far, far));
  EXPECT_FALSE(loose.Near(far, far, 40, 20)); // B has none
  // Not loose: an island that meets B's object as it lies, one deep enough for a disc of the
  // minimum radius (4 x 4: 1.5 pixels deep), one longer than 16 pixels (a sheet's line), and
  // one that a region match places.
  const auto touching = Section(pa, { { 20, 20, 6 } }, { { 28, 20, 30, 22 } });
  ASSERT_EQ(dgi::FindSectionRegions(touching).Regions.size(), 2u);
  EXPECT_EQ(islands(touching).Count(0), 0u);
  EXPECT_EQ(islands(Section(pa, { { 20, 20, 6 } }, { { 40, 20, 44, 24 } })).Count(0), 0u);
  EXPECT_EQ(islands(Section(pa, { { 20, 20, 6 } }, { { 30, 34, 50, 35 } })).Count(0), 0u);
  EXPECT_EQ(islands(Section(pa, { { 20, 20, 6 } }, { { 30, 34, 45, 35 } })).Count(0), 1u); // 15 pixels
  const int        island = regionsA.LabelAt(40, 20);
  dgi::RegionMatch match;
  match.RegionA = island;
  match.RegionB = 0;
  EXPECT_EQ(islands(a, { match }).Count(0), 0u);
  // A thin bit that hangs from a body by a corner (one 8-connected region, two 4-connected
  // pieces) and lies outside B's object is loose too; a long diagonal line, thin everywhere,
  // is not (a sheet's section).
  const auto hung = Section(pa, {}, { { 10, 10, 20, 20 }, { 20, 20, 22, 21 } });
  ASSERT_EQ(dgi::FindSectionRegions(hung).Regions.size(), 1u);
  const auto blockB = Section(pb, {}, { { 12, 10, 22, 20 } });
  const auto hungIslands =
    dgi::LooseIslands(hung, dgi::FindSectionRegions(hung), blockB, dgi::FindSectionRegions(blockB), {}, 1.0, 16, 2);
  EXPECT_EQ(hungIslands.Count(0), 1u);
  EXPECT_TRUE(hungIslands.Near(21, 22, far, far));
  EXPECT_FALSE(hungIslands.Near(15, 15, far, far));
  std::vector<std::array<double, 4>> steps{ { 10, 10, 20, 20 } };
  for (double i = 0; i < 25; ++i)
  {
    steps.push_back({ { 30 + i, 10 + i, 31 + i, 11 + i } });
  }
  const auto line = Section(pa, {}, steps);
  EXPECT_EQ(dgi::FindSectionRegions(line).Regions.size(), 2u);
  EXPECT_EQ(
    dgi::LooseIslands(line, dgi::FindSectionRegions(line), blockB, dgi::FindSectionRegions(blockB), {}, 1.0, 16, 2)
      .Count(0),
    0u);
}

TEST(RegionAlignment, RegionLabelsCoverTheObjectsBoxOnly)
{
  // Two regions (a disc and a bar, 8-connected pieces) on a 200 x 150 grid: the labels are kept
  // for the whole run, so they cover the objects' bounding box, not the grid; LabelAt gives -1
  // outside the objects and beyond the box, and each region's label on its pixels.
  const SectionPose          pose = Pose(200, 150, 0.0);
  std::vector<unsigned char> mask(200 * 150, 0);
  for (std::size_t j = 0; j < 150; ++j)
  {
    for (std::size_t i = 0; i < 200; ++i)
    {
      mask[i + j * 200] = std::pow(i - 60.0, 2) + std::pow(j - 70.0, 2) <= 36.0 || (i >= 80 && i <= 95 && j == 74);
    }
  }
  const CrossSection section(pose, mask, { 0, 0 }, pose.Size, Chamfer34, 1000.0f);
  const auto         regions = dgi::FindSectionRegions(section);
  ASSERT_EQ(regions.Regions.size(), 2u);
  EXPECT_EQ(regions.BoxIndex, (std::array<std::size_t, 2>{ { 54, 64 } }));
  EXPECT_EQ(regions.BoxSize, (std::array<std::size_t, 2>{ { 42, 13 } }));
  EXPECT_EQ(regions.Label.size(), 42u * 13u);
  std::size_t labelled = 0;
  for (std::size_t j = 0; j < 150; ++j)
  {
    for (std::size_t i = 0; i < 200; ++i)
    {
      const int l = regions.LabelAt(static_cast<double>(i), static_cast<double>(j));
      ASSERT_EQ(l >= 0, mask[i + j * 200] != 0) << i << ", " << j;
      if (l >= 0)
      {
        ++labelled;
        EXPECT_EQ(l, i >= 80 ? 1 : 0) << i << ", " << j;
      }
    }
  }
  EXPECT_EQ(labelled, regions.Regions[0].Pixels.size() + regions.Regions[1].Pixels.size());
  EXPECT_EQ(regions.Nearest(100.0, 74.0, pose.Spacing), 1);
  EXPECT_EQ(regions.Nearest(10.0, 10.0, pose.Spacing), 0);
  // An empty section: no region, and -1 everywhere.
  const CrossSection empty(pose, std::vector<unsigned char>(200 * 150, 0), { 0, 0 }, pose.Size, Chamfer34, 1000.0f);
  const auto         none = dgi::FindSectionRegions(empty);
  EXPECT_TRUE(none.Regions.empty());
  EXPECT_EQ(none.LabelAt(60.0, 70.0), -1);
}

TEST(DiscGuidedMethods, APointInsideBothSectionsStaysInside)
{
  // Three axial slices of the vertebrae (test/data/vb-seg_crop_z61-63.nii.gz): a vertebra's
  // outline shrinks from 8204 to 4746 pixels over two slices, the middle one (6764) is the
  // truth. The disc correspondences slide the part that vanishes, and without KeepIntersection
  // that pushed about a thousand voxels inside both sections (and the truth) out.
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(DGI_TEST_DATA_DIR "/vb-seg_crop_z61-63.nii.gz");
  reader->Update();
  const LabelImage * truth = reader->GetOutput();
  auto               sparse = Copy(truth);
  const auto         size = truth->GetLargestPossibleRegion().GetSize();
  for (long j = 0; j < static_cast<long>(size[1]); ++j)
  {
    for (long i = 0; i < static_cast<long>(size[0]); ++i)
    {
      sparse->SetPixel({ { i, j, 1 } }, 0);
    }
  }
  auto run = [&](Method m, bool keep, std::size_t & lost) {
    auto filter = Filter::New();
    filter->SetInput(sparse);
    filter->SetMethod(m);
    filter->SetSliceAxis(2);
    filter->SetKeepIntersection(keep);
    filter->Update();
    std::size_t common = 0, a = 0, b = 0;
    lost = 0;
    for (long j = 0; j < static_cast<long>(size[1]); ++j)
    {
      for (long i = 0; i < static_cast<long>(size[0]); ++i)
      {
        const bool out = filter->GetOutput()->GetPixel({ { i, j, 1 } }) != 0;
        const bool in = truth->GetPixel({ { i, j, 1 } }) != 0;
        lost += !out && sparse->GetPixel({ { i, j, 0 } }) && sparse->GetPixel({ { i, j, 2 } });
        common += out && in;
        a += out;
        b += in;
      }
    }
    return 2.0 * static_cast<double>(common) / static_cast<double>(a + b);
  };
  std::size_t  lost = 0;
  const double shape = run(Method::ShapeBased, true, lost);
  EXPECT_EQ(lost, 0u);
  for (Method m : { Method::DiscGuided, Method::DiscGuidedAligned })
  {
    std::size_t  lostWithout = 0, lostWith = 0;
    const double without = run(m, false, lostWithout);
    const double with = run(m, true, lostWith);
    std::cout << m << ": Dice " << without << " -> " << with << " (shape-based " << shape
              << "), voxels inside both sections lost " << lostWithout << " -> " << lostWith << std::endl;
    EXPECT_GT(lostWithout, 500u) << m; // the failure the rule mends
    EXPECT_EQ(lostWith, 0u) << m;
    EXPECT_GT(with, without + 0.05) << m;
  }
}

TEST(DiscGuidedMethods, TheDenseMapNeedsNoBandMargin)
{
  // The dense map of a label map's own slices reads the correspondence fields on pixels only
  // and computes them without the band's margin; kept intermediates (or surfaces) use the
  // margin. Both give the same labels, voxel for voxel: on the skull at every 2nd slice and on
  // the thin tilted tube (96^3) at every 8th, where the correspondence moves far.
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(DGI_TEST_DATA_DIR "/headsq_bone_thr1250_lcc.nii.gz");
  reader->Update();
  const std::vector<std::pair<LabelImage::Pointer, unsigned int>> cases{
    { Copy(reader->GetOutput()), 2u }, { dgi::phantom::Rasterise(Shape::ThinTiltedTube, 96), 8u }
  };
  for (const auto & c : cases)
  {
    auto sparse = Copy(c.first);
    dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, c.second);
    std::vector<LabelImage::Pointer> outputs;
    for (const bool keep : { false, true })
    {
      auto filter = Filter::New();
      filter->SetInput(sparse);
      filter->SetSliceAxis(2);
      filter->SetKeepIntermediates(keep);
      filter->Update();
      outputs.push_back(filter->GetOutput());
      if (keep)
      {
        ASSERT_FALSE(filter->GetPairCorrespondences().empty());
      }
    }
    const auto  n = outputs[0]->GetLargestPossibleRegion().GetNumberOfPixels();
    std::size_t differ = 0, inside = 0;
    for (std::size_t v = 0; v < n; ++v)
    {
      differ += outputs[0]->GetBufferPointer()[v] != outputs[1]->GetBufferPointer()[v];
      inside += outputs[0]->GetBufferPointer()[v] != 0;
    }
    EXPECT_EQ(differ, 0u) << c.second;
    EXPECT_GT(inside, 1000u) << c.second;
  }
}

TEST(DiscGuidedMethods, DistanceBoxesGiveTheLabelsOfWholeGridFields)
{
  // The union's and the labels' distances cover their bounding box over the sections plus the
  // section margin (16 pixels), the far-point rule beyond. A margin larger than the grid makes
  // every field cover its whole grid: the same labels, voxel for voxel, on the thin tilted tube
  // (its sections move 22 voxels apart at k = 8), two converging tubes and the tiled ball (four
  // labels), on a 160^3 grid where the objects' boxes leave much of each section out.
  for (const Shape shape : { Shape::ThinTiltedTube, Shape::ConvergingTubes, Shape::TiledBall })
  {
    auto sparse = dgi::phantom::Rasterise(shape, 160);
    dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 8);
    std::vector<LabelImage::Pointer> outputs;
    for (const unsigned int margin : { 16u, 1000u })
    {
      auto filter = Filter::New();
      filter->SetInput(sparse);
      filter->SetSliceAxis(2);
      filter->SetSectionMargin(margin);
      filter->SetKeepIntermediates(true);
      filter->Update();
      outputs.push_back(filter->GetOutput());
      const auto & sections = filter->GetSections();
      ASSERT_FALSE(sections.empty());
      for (const auto & section : sections)
      {
        const bool whole = section.GetBoxIndex()[0] == 0 && section.GetBoxIndex()[1] == 0 &&
                           section.GetBoxSize() == section.GetPose().Size;
        if (margin == 1000u)
        {
          EXPECT_TRUE(whole) << static_cast<int>(shape);
        }
        else if (shape == Shape::ThinTiltedTube)
        {
          EXPECT_FALSE(whole); // the tube's box leaves most of each section out
        }
      }
    }
    const auto  n = outputs[0]->GetLargestPossibleRegion().GetNumberOfPixels();
    std::size_t differ = 0, inside = 0;
    for (std::size_t v = 0; v < n; ++v)
    {
      differ += outputs[0]->GetBufferPointer()[v] != outputs[1]->GetBufferPointer()[v];
      inside += outputs[0]->GetBufferPointer()[v] != 0;
    }
    EXPECT_EQ(differ, 0u) << static_cast<int>(shape);
    EXPECT_GT(inside, 1000u) << static_cast<int>(shape);
  }
}

// Issue targets on phantoms at 160^3 (k = 8 unless said otherwise).
TEST(DiscGuidedMethods, TwoLeaningTubesStayApart)
{
  // Two tubes 4 voxels apart, each moving 5 voxels between annotated sections.
  const auto truth = dgi::phantom::Rasterise(Shape::TwoLeaningTubes, 160);
  for (Method m : { Method::DiscGuided, Method::DiscGuidedAligned })
  {
    const auto s = Evaluate(truth, 8, m);
    EXPECT_EQ(s.ResultComponents, 2u) << m;
    EXPECT_GE(s.Dice, 0.97) << m; // measured 0.972
  }
  EXPECT_EQ(Evaluate(truth, 8, Method::ShapeBased).ResultComponents, 1u); // shape-based merges them
  // Every 12th slice each tube moves by about half the tubes' spacing: the inner tube of each
  // section is as near to both of the other's, and only the outer tubes' claims pair them up
  // (MatchRegions). Measured 0.9837 in two pieces; without the claims 0.9556 in one.
  const auto k12 = Evaluate(truth, 12, Method::DiscGuidedAligned);
  EXPECT_EQ(k12.ResultComponents, 2u);
  EXPECT_GE(k12.Dice, 0.98);
}

TEST(DiscGuidedMethods, ConvergingTubesStayApart)
{
  // Two tubes leaning towards each other, their gap closing from 74 voxels to 4 (issue 20's
  // held-out case: 0.965 in two pieces, target 0.97). Measured 0.9782 at k = 8 and k = 12
  // (shape-based 0.9703 and 0.9698).
  const auto truth = dgi::phantom::Rasterise(Shape::ConvergingTubes, 160);
  for (const unsigned int k : { 8u, 12u })
  {
    const auto s = Evaluate(truth, k, Method::DiscGuidedAligned);
    EXPECT_EQ(s.TruthComponents, 2u) << k;
    EXPECT_EQ(s.ResultComponents, 2u) << k;
    EXPECT_GE(s.Dice, 0.975) << k;
  }
}

TEST(DiscGuidedMethods, SkullFragmentsJoinTheirNeighbours)
{
  // The thin skull (headsq): bits of bone on a kept slice, cut off where the bone bends out of
  // the plane or hanging from it by a corner, used to be carried away from their neighbours by
  // the bodies' correspondence (LooseIslands). Measured, pieces (Dice): every 4th slice 17
  // (0.9008) -> 8 (0.9012), every 6th 13 (0.8518) -> 9 (0.8518); shape-based 7 and 8. The
  // truth is one piece (two in the span at k = 6).
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(DGI_TEST_DATA_DIR "/headsq_bone_thr1250_lcc.nii.gz");
  reader->Update();
  const auto k4 = Evaluate(reader->GetOutput(), 4, Method::DiscGuidedAligned);
  EXPECT_LE(k4.ResultComponents, 8u);
  EXPECT_GE(k4.Dice, 0.9008);
  const auto k6 = Evaluate(reader->GetOutput(), 6, Method::DiscGuidedAligned);
  EXPECT_LE(k6.ResultComponents, 9u);
  EXPECT_GE(k6.Dice, 0.8515);
}

TEST(DiscGuidedMethods, ThinTiltedTubeStaysConnected)
{
  // Radius 3, tilted 70 degrees: sections 22 voxels apart in-plane at k = 8, not overlapping.
  const auto truth = dgi::phantom::Rasterise(Shape::ThinTiltedTube, 160);
  const auto k8 = Evaluate(truth, 8, Method::DiscGuidedAligned);
  EXPECT_EQ(k8.ResultComponents, 1u);
  EXPECT_GE(k8.Dice, 0.85); // measured 0.926 (shape-based 0.29 in 7 pieces)
  const auto k4 = Evaluate(truth, 4, Method::DiscGuidedAligned);
  EXPECT_EQ(k4.ResultComponents, 1u);
  EXPECT_GE(k4.Dice, 0.96); // measured 0.970 (the target)
}

TEST(DiscGuidedMethods, ThinObliqueSheetStaysInOnePiece)
{
  // A plate one voxel thick, oblique to all three axes: its sections are lines of diagonal
  // steps. Without the sections' corner contacts (CrossSection) the default method gave 98
  // pieces at k = 3 (Dice 0.831) and 626 at k = 5 (Dice 0.514).
  const auto truth = dgi::phantom::Rasterise(Shape::ThinObliqueSheet, 64);
  const auto k3 = Evaluate(truth, 3, Method::DiscGuidedAligned);
  EXPECT_EQ(k3.TruthComponents, 1u);
  EXPECT_EQ(k3.ResultComponents, 1u);
  EXPECT_GE(k3.Dice, 0.91); // measured 0.927
  const auto k5 = Evaluate(truth, 5, Method::DiscGuidedAligned);
  EXPECT_LE(k5.ResultComponents, 3u); // measured 2
  EXPECT_GE(k5.Dice, 0.88);           // measured 0.893
}

TEST(DiscGuidedMethods, CurvatureRestoresTheChordsOfConvexBodies)
{
  // Linear blending along the correspondence cuts a convex body's chords short between the
  // sections; the curvature term bends them where the neighbouring sections agree (64^3,
  // linear -> curved, measured: sphere k=8 0.978 -> 0.984, volume -4.1% -> -2.3%; k=12
  // 0.952 -> 0.977, -9.1% -> -4.1%; two touching bodies of two labels k=8 0.910 -> 0.935).
  struct Case
  {
    Shape        shape;
    unsigned int k;
    double       gain; // least Dice gain
  };
  for (const Case & c : { Case{ Shape::Sphere, 8, 0.004 },
                          Case{ Shape::Sphere, 12, 0.02 },
                          Case{ Shape::TwoBodiesTwoLabels, 8, 0.015 } })
  {
    // All labels as one: the union's outline is what the term bends.
    auto binary = [](LabelImage * image) {
      for (std::size_t v = 0; v < image->GetLargestPossibleRegion().GetNumberOfPixels(); ++v)
      {
        image->GetBufferPointer()[v] = image->GetBufferPointer()[v] != 0;
      }
    };
    const auto truth = dgi::phantom::Rasterise(c.shape, 64);
    auto       truthUnion = Copy(truth);
    binary(truthUnion);
    auto union1 = [&](bool curvature) {
      auto r = Interpolate(truth, c.k, Method::DiscGuidedAligned, curvature);
      binary(r.first);
      return dgi::evaluation::Compare(r.first.GetPointer(), truthUnion.GetPointer(), 1, r.second);
    };
    const auto linear = union1(false);
    const auto curved = union1(true);
    std::cout << static_cast<int>(c.shape) << " k=" << c.k << ": Dice " << linear.Dice << " -> " << curved.Dice
              << ", volume " << linear.VolumeErrorPercent << "% -> " << curved.VolumeErrorPercent << "%" << std::endl;
    EXPECT_GE(curved.Dice, linear.Dice + c.gain) << c.k;
    EXPECT_LT(std::abs(curved.VolumeErrorPercent), 0.7 * std::abs(linear.VolumeErrorPercent)) << c.k;
    EXPECT_EQ(curved.ResultComponents, linear.ResultComponents) << c.k;
  }
}

TEST(DiscGuidedMethods, CurvatureBendsWhereLabelsMeet)
{
  // The tiled ball's core (label 6) meets only other labels: its outline comes from the labels'
  // distances alone, which the union's term does not reach. Measured (96^3, linear -> curved):
  // k=8 Dice 0.9469 -> 0.9588, volume -4.96% -> -2.28%; k=12 0.8811 -> 0.9269, -10.55% -> -2.57%.
  struct Case
  {
    unsigned int k;
    double       gain; // least Dice gain
  };
  const auto truth = dgi::phantom::Rasterise(Shape::TiledBall, 96);
  for (const Case & c : { Case{ 8, 0.008 }, Case{ 12, 0.03 } })
  {
    const auto linear = Evaluate(truth, c.k, Method::DiscGuidedAligned, 6, false);
    const auto curved = Evaluate(truth, c.k, Method::DiscGuidedAligned, 6, true);
    EXPECT_GE(curved.Dice, linear.Dice + c.gain) << c.k;
    EXPECT_LT(std::abs(curved.VolumeErrorPercent), 0.6 * std::abs(linear.VolumeErrorPercent)) << c.k;
  }
  // Labels that move with their object: a vessel's lumen inside its wall, whose sections lie
  // beside each other, follows the union's correspondence, curved or not (measured 0.9240
  // linear, 0.9250 curved, one piece; along the plain ray instead it breaks, 0.58 in 8 pieces).
  const auto vessel = dgi::phantom::Rasterise(Shape::TiltedVessel, 160);
  const auto linearLumen = Evaluate(vessel, 8, Method::DiscGuidedAligned, 2, false);
  const auto curvedLumen = Evaluate(vessel, 8, Method::DiscGuidedAligned, 2, true);
  EXPECT_EQ(curvedLumen.ResultComponents, 1u);
  EXPECT_GE(curvedLumen.Dice, 0.91);
  EXPECT_GE(curvedLumen.Dice, linearLumen.Dice - 0.002);
}

TEST(DiscGuidedMethods, CurvatureLeavesThinBodiesAndTiesAlone)
{
  // On bodies a few voxels thick the neighbouring sections' correspondence can land beside
  // the body, and the middle slices of a gap of 2 are full of exact ties: the term's depth
  // limit and its noise margin keep both as the linear blend has them (measured, linear ->
  // curved: thin tilted tube k=8 0.7742 -> 0.7748; two leaning tubes k=2 0.9873 -> 0.9873;
  // without the limits 0.677 and 0.976).
  const auto tube = dgi::phantom::Rasterise(Shape::ThinTiltedTube, 64);
  EXPECT_GE(Evaluate(tube, 8, Method::DiscGuidedAligned).Dice,
            Evaluate(tube, 8, Method::DiscGuidedAligned, 1, false).Dice - 0.002);
  const auto tubes = dgi::phantom::Rasterise(Shape::TwoLeaningTubes, 64);
  EXPECT_GE(Evaluate(tubes, 2, Method::DiscGuidedAligned).Dice,
            Evaluate(tubes, 2, Method::DiscGuidedAligned, 1, false).Dice - 0.0005);
}

TEST(DiscGuidedMethods, TheCurvatureTermsBoundsHoldForTheDenseMap)
{
  // The dense map asks only the sign, skips the term where the linear value is farther from 0
  // than the term's bound, and passes over points whose bound (SurelyOutside, the rows' jumps)
  // is below 0: every voxel's label must still be the sign of the full distance (the ellipsoid
  // and the standing torus, whose sections split and join, at every 8th slice, 64^3).
  for (Shape shape : { Shape::Ellipsoid, Shape::TorusStanding })
  {
    auto sparse = dgi::phantom::Rasterise(shape, 64);
    dgi::phantom::KeepEveryKthSlice(sparse.GetPointer(), 2, 8);
    auto filter = Filter::New();
    filter->SetInput(sparse);
    filter->SetSliceAxis(2);
    filter->KeepDistanceFunctionOn();
    filter->Update();
    const auto * output = filter->GetOutput();
    const auto & function = filter->GetDistanceOutput()->GetSequences()[0]->GetFunction();
    std::size_t  inside = 0, differ = 0, curved = 0;
    auto         linearFilter = Filter::New();
    linearFilter->SetInput(sparse);
    linearFilter->SetSliceAxis(2);
    linearFilter->SetCurvature(false);
    linearFilter->Update();
    for (itk::ImageRegionConstIteratorWithIndex<LabelImage> it(output, output->GetLargestPossibleRegion());
         !it.IsAtEnd();
         ++it)
    {
      LabelImage::PointType p;
      output->TransformIndexToPhysicalPoint(it.GetIndex(), p);
      dgi::SectionSequence::Ray ray;
      const double              d = function.UnionDistance(dgi::section_math::MakeVec3(p[0], p[1], p[2]), ray);
      const bool                in = it.Get() != 0;
      inside += in;
      differ += in != (d >= 0.0);
      curved += in != (linearFilter->GetOutput()->GetPixel(it.GetIndex()) != 0);
    }
    EXPECT_EQ(differ, 0u) << static_cast<int>(shape);
    EXPECT_GT(inside, 3000u) << static_cast<int>(shape);
    EXPECT_GT(curved, 200u) << static_cast<int>(shape); // the term changed voxels
    std::cout << static_cast<int>(shape) << ": " << curved << " voxels changed by the curvature term" << std::endl;
  }
}

TEST(DiscGuidedMethods, AtLeastShapeBasedOnSmoothPhantoms)
{
  for (Shape shape : { Shape::Sphere, Shape::Ellipsoid, Shape::YBranch, Shape::TorusStanding })
  {
    const auto truth = dgi::phantom::Rasterise(shape, 160);
    const auto shapeBased = Evaluate(truth, 8, Method::ShapeBased);
    for (Method m : { Method::DiscGuided, Method::DiscGuidedAligned })
    {
      const auto s = Evaluate(truth, 8, m);
      EXPECT_GE(s.Dice, shapeBased.Dice - 1e-4) << static_cast<int>(shape) << " " << m;
      EXPECT_EQ(s.ResultComponents, s.TruthComponents) << static_cast<int>(shape) << " " << m;
    }
  }
}

TEST(DiscGuidedMethods, BaselinesRunAndAreReasonable)
{
  const auto truth = dgi::phantom::Rasterise(Shape::Sphere, 96);
  EXPECT_GE(Evaluate(truth, 6, Method::CentroidGuided).Dice, 0.98);
  EXPECT_GE(Evaluate(truth, 6, Method::DiscGuided1999).Dice, 0.98);
  // The centroid-guided baseline aligns the non-overlapping sections of the tilted tube.
  const auto tube = dgi::phantom::Rasterise(Shape::ThinTiltedTube, 160);
  EXPECT_GE(Evaluate(tube, 8, Method::CentroidGuided).Dice, 0.90);
}

TEST(DiscGuidedMethods, RealMultiLabelMapAboveShapeBased)
{
  // MRIcrop (8 labels), every 4th axial slice: mean per-label Dice above shape-based.
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(DGI_TEST_DATA_DIR "/MRIcrop-seg.nii.gz");
  reader->Update();
  const LabelImage * truth = reader->GetOutput();
  auto               mean = [truth](Method m) {
    const auto r = Interpolate(truth, 4, m);
    double     sum = 0.0;
    for (LabelImage::PixelType l = 1; l <= 8; ++l)
    {
      sum += dgi::evaluation::Compare(r.first.GetPointer(), truth, l, r.second).Dice;
    }
    return sum / 8.0;
  };
  const double shape = mean(Method::ShapeBased);
  EXPECT_GT(mean(Method::DiscGuided), shape);
  EXPECT_GT(mean(Method::DiscGuidedAligned), shape);
}

TEST(DiscGuidedMethods, TiledAtlasLabelsStayWhereDrawnWhereTheUnionBarelyMoves)
{
  // A 40^3 block of the JHU atlas (48 labels that tile 89% of it), every 4th axial slice. The
  // union's correspondence comes from the union's outline; on most pairs it lands fewer of a
  // section's labelled pixels on their own label of the other section than the plain projection,
  // and the labels are compared along the plain ray there (ChooseLabelRays). Mean per-label
  // Dice measured 0.8231; along the moved ray on every pair 0.8166. (The tilted vessel's lumen,
  // which moves with its wall, keeps the moved ray: CurvatureBendsWhereLabelsMeet.)
  auto reader = itk::ImageFileReader<LabelImage>::New();
  reader->SetFileName(DGI_TEST_DATA_DIR "/jhu189_crop40.nii.gz");
  reader->Update();
  const LabelImage *              truth = reader->GetOutput();
  const auto                      r = Interpolate(truth, 4, Method::DiscGuidedAligned);
  std::set<LabelImage::PixelType> labels;
  for (itk::ImageRegionConstIterator<LabelImage> it(truth, r.second); !it.IsAtEnd(); ++it)
  {
    if (it.Get() != 0)
    {
      labels.insert(it.Get());
    }
  }
  ASSERT_EQ(labels.size(), 48u);
  double sum = 0.0;
  for (const auto l : labels)
  {
    sum += dgi::evaluation::Compare(r.first.GetPointer(), truth, l, r.second).Dice;
  }
  EXPECT_GE(sum / static_cast<double>(labels.size()), 0.821);
}

namespace
{
// A tiled multi-label sequence, as an atlas: every pixel of a section belongs to the label of
// its nearest seed (seeds drift from section to section; some labels are absent from some
// sections), each label's distance on its bounding box grown by 3 pixels.
struct TiledSections
{
  TiledSections()
  {
    std::mt19937                           random(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const std::size_t                      nx = 61, ny = 47, nLabels = 14;
    std::vector<std::array<double, 2>>     seeds(nLabels);
    for (auto & s : seeds)
    {
      s = { u(random) * nx, u(random) * ny };
    }
    for (std::size_t k = 0; k < 3; ++k)
    {
      Poses.push_back(Pose(nx, ny, 4.0 * static_cast<double>(k), 0.8));
    }
    Sequence = dgi::SectionSequence(Poses);
    LabelSections.assign(nLabels, std::vector<CrossSection>(Poses.size()));
    for (std::size_t k = 0; k < Poses.size(); ++k)
    {
      std::vector<unsigned char> tile(nx * ny), any(nx * ny);
      for (std::size_t p = 0; p < tile.size(); ++p)
      {
        const double x = static_cast<double>(p % nx), y = static_cast<double>(p / nx);
        double       best = 1e9;
        for (std::size_t l = 0; l < nLabels; ++l)
        {
          // Labels 3 and 8 are absent from section 1, label 5 from sections 0 and 2.
          if (((l == 3 || l == 8) && k == 1) || (l == 5 && k != 1))
          {
            continue;
          }
          const double d = std::hypot(x - seeds[l][0] - 2.0 * k, y - seeds[l][1] + 1.5 * k);
          if (d < best)
          {
            best = d;
            tile[p] = static_cast<unsigned char>(l);
          }
        }
        // A background margin around the tiled region.
        any[p] = x > 4 && y > 3 && x < nx - 5 && y < ny - 4;
      }
      Union.emplace_back(Poses[k], any, std::array<std::size_t, 2>{ 0, 0 }, Poses[k].Size, Chamfer34, 100.0f);
      for (std::size_t l = 0; l < nLabels; ++l)
      {
        std::vector<unsigned char> mask(tile.size());
        std::size_t                lo[2] = { nx, ny }, hi[2] = { 0, 0 };
        for (std::size_t p = 0; p < tile.size(); ++p)
        {
          mask[p] = any[p] && tile[p] == l;
          if (mask[p])
          {
            lo[0] = std::min(lo[0], p % nx), lo[1] = std::min(lo[1], p / nx);
            hi[0] = std::max(hi[0], p % nx + 1), hi[1] = std::max(hi[1], p / nx + 1);
          }
        }
        if (hi[0] == 0)
        {
          LabelSections[l][k] = CrossSection::Empty(Poses[k], 100.0f);
          continue;
        }
        const std::array<std::size_t, 2> from{ lo[0] > 3 ? lo[0] - 3 : 0, lo[1] > 3 ? lo[1] - 3 : 0 };
        const std::array<std::size_t, 2> to{ std::min(nx, hi[0] + 3), std::min(ny, hi[1] + 3) };
        LabelSections[l][k] =
          CrossSection(Poses[k], mask, from, { to[0] - from[0], to[1] - from[1] }, Chamfer34, 100.0f);
      }
      Candidates.emplace_back(LabelSections, k, 8 * 0.8);
    }
    for (std::size_t l = 0; l < nLabels; ++l)
    {
      Labels.push_back(static_cast<unsigned char>(l + 1));
    }
  }

  std::vector<SectionPose>               Poses;
  dgi::SectionSequence                   Sequence;
  std::vector<CrossSection>              Union;
  std::vector<std::vector<CrossSection>> LabelSections;
  std::vector<dgi::LabelCandidates>      Candidates;
  std::vector<unsigned char>             Labels;
};
} // namespace

TEST(LabelCandidates, BoundEveryLabelOfATile)
{
  // At any point of the plane (beyond the grid too), a listed label's distance is at most its
  // bound in the tile, and an unlisted label's is below -reach.
  const TiledSections                    tiled;
  std::mt19937                           random(5);
  std::uniform_real_distribution<double> u(-12.0, 72.0);
  std::size_t                            listed = 0, unlisted = 0;
  for (std::size_t k = 0; k < tiled.Poses.size(); ++k)
  {
    const auto & candidates = tiled.Candidates[k];
    for (int n = 0; n < 4000; ++n)
    {
      const double                       i = u(random), j = u(random) * 0.8;
      const dgi::LabelCandidates::Entry *first, *last;
      candidates.At(i, j, first, last);
      for (std::size_t l = 0; l < tiled.Labels.size(); ++l)
      {
        const double v = tiled.LabelSections[l][k].Sample(i, j);
        const auto * e = std::find_if(first, last, [l](const auto & entry) { return entry.Label == l; });
        if (e != last)
        {
          ASSERT_LE(v, e->Bound + 1e-5) << "label " << l << " at " << i << ", " << j;
          ++listed;
        }
        else
        {
          ASSERT_LT(v, -candidates.GetReach()) << "label " << l << " at " << i << ", " << j;
          ++unlisted;
        }
      }
    }
  }
  // Most labels are far from most points.
  EXPECT_GT(unlisted, 2 * listed);
}

TEST(LabelCandidates, TheSameLabelsAndSurfaceDistancesAsSamplingEveryLabel)
{
  // The search of the largest label distance through the tiles gives, bit for bit, the label
  // and every label's surface distance of the search over all labels, at points between the
  // sections (off their pixels), on them, and beyond the end sections; also with the curvature
  // term (here along a zero correspondence), which the search leaves out of the labels that
  // cannot reach the largest distance, and which raises the tiles' bounds by its slack.
  const TiledSections                        tiled;
  const std::vector<dgi::PairCorrespondence> zero(tiled.Poses.size() - 1);
  for (const bool curved : { false, true })
  {
    dgi::InterpolationGuidance plain;
    if (curved)
    {
      plain.Correspondence = &zero;
      plain.Curvature = 1.0;
    }
    dgi::InterpolationGuidance indexed = plain;
    indexed.Candidates = &tiled.Candidates;
    const dgi::InterpolatedLabelFunction<unsigned char> all(
      &tiled.Sequence, &tiled.Union, tiled.Labels, &tiled.LabelSections, plain);
    const dgi::InterpolatedLabelFunction<unsigned char> fast(
      &tiled.Sequence, &tiled.Union, tiled.Labels, &tiled.LabelSections, indexed);
    std::mt19937                           random(3);
    std::uniform_real_distribution<double> ux(-5.0, 53.0), uy(-5.0, 42.0), uz(-2.0, 10.0);
    std::size_t                            labelled = 0;
    for (int n = 0; n < 20000; ++n)
    {
      const auto x =
        dgi::section_math::MakeVec3(ux(random), uy(random), n % 4 == 0 ? std::round(uz(random)) : uz(random));
      double     dAll, dFast;
      const auto label = all.Evaluate(x, dAll);
      ASSERT_EQ(label, fast.Evaluate(x, dFast)) << x << (curved ? " curved" : "");
      labelled += label != 0;
      for (std::size_t l = 0; l < tiled.Labels.size(); ++l)
      {
        ASSERT_EQ(all.SurfaceDistance(x, l, 2.0), fast.SurfaceDistance(x, l, 2.0))
          << "label " << l << " at " << x << (curved ? " curved" : "");
      }
    }
    EXPECT_GT(labelled, 5000u);
  }
}

TEST(LabelCandidates, TheCurvatureTermMovesWhereLabelsMeet)
{
  // With the term, some points between the sections change label (the labels' own sections
  // bend their distances), none on the sections, and only a few of the points inside.
  const TiledSections                        tiled;
  const std::vector<dgi::PairCorrespondence> zero(tiled.Poses.size() - 1);
  dgi::InterpolationGuidance                 curvedGuidance;
  curvedGuidance.Correspondence = &zero;
  curvedGuidance.Curvature = 1.0;
  curvedGuidance.Candidates = &tiled.Candidates;
  dgi::InterpolationGuidance linearGuidance = curvedGuidance;
  linearGuidance.Curvature = 0.0;
  const dgi::InterpolatedLabelFunction<unsigned char> linear(
    &tiled.Sequence, &tiled.Union, tiled.Labels, &tiled.LabelSections, linearGuidance);
  const dgi::InterpolatedLabelFunction<unsigned char> curved(
    &tiled.Sequence, &tiled.Union, tiled.Labels, &tiled.LabelSections, curvedGuidance);
  std::size_t changed = 0, inside = 0;
  for (double z = 0.0; z <= 8.0; z += 0.5)
  {
    for (double y = 0.0; y < 37.0; y += 0.8)
    {
      for (double x = 0.0; x < 48.0; x += 0.8)
      {
        const auto x3 = dgi::section_math::MakeVec3(x, y, z);
        double     uLinear, uCurved;
        const auto a = linear.Evaluate(x3, uLinear);
        const auto b = curved.Evaluate(x3, uCurved);
        if (a == 0 || b == 0)
        {
          continue; // the union's own term moves its outline; only labels inside it count here
        }
        ++inside;
        if (a != b)
        {
          ++changed;
          EXPECT_NE(std::fmod(z, 4.0), 0.0) << x3; // a section's labels stay as drawn
        }
      }
    }
  }
  EXPECT_GT(changed, 0u);
  EXPECT_LT(changed, inside / 5);
}
