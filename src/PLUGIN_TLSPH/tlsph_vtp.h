/* -*- c++ -*- ----------------------------------------------------------
   TLSPH plugin: a triangle mesh as a VTK PolyData file (.vtp, ASCII) with one value per
   face (CellData), which OVITO and ParaView import as a surface mesh with face
   properties. No LAMMPS dependency.
------------------------------------------------------------------------- */
#ifndef TLSPH_VTP_H
#define TLSPH_VTP_H

#include "tlsph_stl.h"

#include <string>
#include <vector>

namespace TLSPH {

struct CellArray {
  std::string name;
  bool integer;                        // Int32 (the values rounded) or Float64
  const std::vector<double> *values;   // one per face
};

// write mesh, every vertex shifted by shift, with the face arrays (the first is the
// active scalar); false when the file cannot be written (errno tells why)
bool write_vtp(const std::string &path, const Mesh &mesh, const Vec3 &shift,
               const std::vector<CellArray> &cells);

}    // namespace TLSPH
#endif
