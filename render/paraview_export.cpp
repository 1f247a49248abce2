#include "render/paraview_export.hpp"

#include <fstream>
#include <regex>
#include <sstream>

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkTypeUInt64Array.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>

#include "engine/atomic_file.hpp"

namespace riser::render {
namespace {

template <class Writer>
void write_atomically(Writer* writer, const std::filesystem::path& path) {
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  writer->WriteToOutputStringOn();
  if (writer->Write() == 0) throw OutputError(path.string() + ": the VTK writer failed");
  write_file_atomically(path, writer->GetOutputString());
}

vtkSmartPointer<vtkDoubleArray> named(const char* name, int components, vtkIdType tuples) {
  auto a = vtkSmartPointer<vtkDoubleArray>::New();
  a->SetName(name);
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(tuples);
  return a;
}

}  // namespace

void write_particles_vtp(const std::filesystem::path& path, const Snapshot& s) {
  const auto n = static_cast<vtkIdType>(s.particles());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  auto velocity = named("velocity", 3, n);
  auto spin = named("spin", 1, n);
  auto radius = named("radius", 1, n);
  vtkNew<vtkTypeUInt64Array> id;
  id->SetName("id");
  id->SetNumberOfValues(n);
  vtkNew<vtkCellArray> verts;
  for (vtkIdType i = 0; i < n; ++i) {
    points->SetPoint(i, s.x[i], s.y[i], 0.0);
    velocity->SetTuple3(i, s.vx[i], s.vy[i], 0.0);
    spin->SetValue(i, s.omega[i]);
    radius->SetValue(i, s.radius[i]);
    id->SetValue(i, s.id[i]);
    verts->InsertNextCell(1, &i);
  }
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(verts);
  poly->GetPointData()->AddArray(velocity);
  poly->GetPointData()->AddArray(spin);
  poly->GetPointData()->AddArray(radius);
  poly->GetPointData()->AddArray(id);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputData(poly);
  write_atomically(writer.Get(), path);
}

void write_gas_vti(const std::filesystem::path& path, const Snapshot& s) {
  const SnapshotGas& g = s.gas;
  vtkNew<vtkImageData> image;
  image->SetDimensions(g.nx + 1, g.ny + 1, 1);
  image->SetSpacing(g.dx, g.dy, 1.0);
  image->SetOrigin(0.0, 0.0, 0.0);
  const auto cells = static_cast<vtkIdType>(g.nx) * g.ny;
  auto solids = named("solids_fraction", 1, cells);
  auto velocity = named("gas_velocity", 3, cells);
  auto pressure = named("pressure", 1, cells);
  auto vorticity = named("vorticity", 1, cells);
  for (vtkIdType k = 0; k < cells; ++k) {
    solids->SetValue(k, g.solids_fraction[k]);
    velocity->SetTuple3(k, g.u[k], g.v[k], 0.0);
    pressure->SetValue(k, g.pressure[k]);
    vorticity->SetValue(k, g.vorticity[k]);
  }
  for (vtkDoubleArray* a : {solids.Get(), velocity.Get(), pressure.Get(), vorticity.Get()})
    image->GetCellData()->AddArray(a);
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputData(image);
  write_atomically(writer.Get(), path);
}

PvdSeries::PvdSeries(std::filesystem::path pvd) : pvd_(std::move(pvd)) {}

PvdSeries::PvdSeries(std::filesystem::path pvd, double t_s) : pvd_(std::move(pvd)) {
  std::ifstream in(pvd_);
  if (!in) return;
  std::stringstream text;
  text << in.rdbuf();
  // Our own files: one <DataSet timestep="..." ... file="..."/> per line.
  static const std::regex entry(R"re(<DataSet timestep="([^"]+)"[^>]*file="([^"]+)")re");
  const std::string s = text.str();
  for (auto it = std::sregex_iterator(s.begin(), s.end(), entry); it != std::sregex_iterator(); ++it) {
    const double t = std::stod((*it)[1].str());
    if (t <= t_s * (1.0 + 1e-12)) entries_.emplace_back(t, (*it)[2].str());
  }
}

std::string PvdSeries::next_file(const std::string& stem, const std::string& extension) const {
  return fmt::format("{}_{:05d}.{}", stem, entries_.size(), extension);
}

void PvdSeries::add(double t_s, const std::string& file) {
  entries_.emplace_back(t_s, file);
  std::string xml = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : entries_)
    xml += fmt::format("    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n", t, f);
  xml += "  </Collection>\n</VTKFile>\n";
  write_file_atomically(pvd_, xml);
}

}  // namespace riser::render
