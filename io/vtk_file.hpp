// A snapshot's VTK file with its data copied out of the live state, so that it can be written
// later, on the output thread (io/output_thread.hpp), while the next step computes. Every VTK
// file of a run goes through write_prepared: a temporary file and a rename (never half
// written), inline binary with zlib (VTK 9.1 and ParaView 5.11 on Debian 12 cannot read
// appended data with that release's libexpat).
#pragma once
#include <vtkDataObject.h>
#include <vtkSmartPointer.h>

#include <string>

namespace fictio::io {

struct PreparedVtk {
  vtkSmartPointer<vtkDataObject> data;  // vtkImageData → .vti, vtkPolyData → .vtp
  std::string dir, name;                // the file DIR/NAME
  // the gas fields only: the ε = iso_level isosurface of `data`'s void_fraction (VTK's flying
  // edges on ε averaged to the grid points), to DIR/iso_name; iso_level 0: none
  double iso_level = 0.0;
  std::string iso_name;
};

// Writes the file (and the isosurface); throws std::runtime_error naming the file on failure.
void write_prepared(const PreparedVtk& file);

}  // namespace fictio::io
