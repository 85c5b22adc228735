#include "dgiContourTracing.h"

#include <vtkCellArray.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges2D.h>
#include <vtkIdList.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStripper.h>

namespace dgi
{

std::vector<Contour3D>
ContoursOfSamples(const std::vector<float> & samples, const PlaneStack & stack, std::size_t k)
{
  std::vector<Contour3D> contours;
  bool                   any = false;
  for (const float s : samples)
  {
    any = any || s > 0.0f;
  }
  if (!any)
  {
    return contours;
  }
  // The samples with a ring of outside around them, pixel (i, j) at (i - 1, j - 1).
  const std::size_t    w = stack.Width + 2, h = stack.Height + 2;
  vtkNew<vtkImageData> image;
  image->SetDimensions(static_cast<int>(w), static_cast<int>(h), 1);
  image->SetOrigin(-1.0, -1.0, 0.0);
  image->SetSpacing(1.0, 1.0, 1.0);
  vtkNew<vtkFloatArray> values;
  values->SetNumberOfTuples(static_cast<vtkIdType>(w * h));
  for (std::size_t j = 0; j < h; ++j)
  {
    for (std::size_t i = 0; i < w; ++i)
    {
      const bool inside = i > 0 && j > 0 && i <= stack.Width && j <= stack.Height;
      values->SetValue(static_cast<vtkIdType>(i + j * w), inside ? samples[(i - 1) + (j - 1) * stack.Width] : -1.0f);
    }
  }
  image->GetPointData()->SetScalars(values);
  vtkNew<vtkFlyingEdges2D> edges;
  edges->SetInputData(image);
  edges->SetValue(0, 0.0);
  vtkNew<vtkStripper> stripper;
  stripper->SetInputConnection(edges->GetOutputPort());
  stripper->JoinContiguousSegmentsOn();
  stripper->Update();
  vtkPolyData *     lines = stripper->GetOutput();
  vtkCellArray *    cells = lines->GetLines();
  vtkNew<vtkIdList> ids;
  cells->InitTraversal();
  while (cells->GetNextCell(ids))
  {
    vtkIdType n = ids->GetNumberOfIds();
    if (n > 1 && ids->GetId(0) == ids->GetId(n - 1))
    {
      --n; // the loop's closing point
    }
    if (n < 3)
    {
      continue;
    }
    Contour3D contour;
    for (vtkIdType p = 0; p < n; ++p)
    {
      double x[3];
      lines->GetPoint(ids->GetId(p), x);
      contour.push_back(stack.Point(static_cast<double>(k), x[0], x[1]));
    }
    contours.push_back(std::move(contour));
  }
  return contours;
}

} // namespace dgi
