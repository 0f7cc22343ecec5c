#include "io/vtk_file.hpp"

#include <vtkCellData.h>
#include <vtkCellDataToPointData.h>
#include <vtkErrorCode.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLWriter.h>

#include <filesystem>
#include <stdexcept>

namespace fictio::io {

namespace {
// Through DIR/NAME.tmp.<ext> and a rename; the writer's input already set.
void write_through(vtkXMLWriter* writer, const std::string& path, const char* ext) {
  const std::string tmp = path + ".tmp." + ext;
  writer->SetFileName(tmp.c_str());
  writer->SetDataModeToBinary();  // inline binary: appended data is unreadable there (above)
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1 || writer->GetErrorCode() != vtkErrorCode::NoError) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("cannot write " + path);
  }
  std::filesystem::rename(tmp, path);
}
}  // namespace

void write_prepared(const PreparedVtk& file) {
  const std::string path = file.dir + "/" + file.name;
  if (auto* image = vtkImageData::SafeDownCast(file.data)) {
    vtkNew<vtkXMLImageDataWriter> writer;
    writer->SetInputData(image);
    write_through(writer, path, "vti");
    if (!(file.iso_level > 0.0)) return;
    // only ε goes to the points (the other arrays would cost ~50 bytes per cell)
    vtkNew<vtkImageData> eps_image;
    eps_image->CopyStructure(image);
    eps_image->GetCellData()->AddArray(image->GetCellData()->GetArray("void_fraction"));
    vtkNew<vtkCellDataToPointData> to_points;
    to_points->SetInputData(eps_image);
    to_points->PassCellDataOff();
    vtkNew<vtkFlyingEdges3D> iso;
    iso->SetInputConnection(to_points->GetOutputPort());
    iso->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "void_fraction");
    iso->SetValue(0, file.iso_level);
    iso->ComputeNormalsOn();
    iso->ComputeScalarsOff();
    iso->InterpolateAttributesOn();
    vtkNew<vtkXMLPolyDataWriter> iso_writer;
    iso_writer->SetInputConnection(iso->GetOutputPort());
    write_through(iso_writer, file.dir + "/" + file.iso_name, "vtp");
    return;
  }
  if (auto* poly = vtkPolyData::SafeDownCast(file.data)) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetInputData(poly);
    write_through(writer, path, "vtp");
    return;
  }
  throw std::logic_error("write_prepared: neither image nor poly data for " + path);
}

}  // namespace fictio::io
