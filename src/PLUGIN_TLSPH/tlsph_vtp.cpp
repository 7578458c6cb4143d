/* ----------------------------------------------------------------------
   TLSPH plugin: VTK PolyData writer (see tlsph_vtp.h)
------------------------------------------------------------------------- */

#include "tlsph_vtp.h"

#include <cmath>
#include <cstdio>

namespace TLSPH {

bool write_vtp(const std::string &path, const Mesh &mesh, const Vec3 &shift,
               const std::vector<CellArray> &cells)
{
  FILE *fp = fopen(path.c_str(), "w");
  if (!fp) return false;
  const int nv = mesh.vertices.size(), nf = mesh.faces.size();
  fprintf(fp,
          "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
          "byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\"%d\" "
          "NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"%d\">\n"
          "<Points>\n<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" "
          "format=\"ascii\">\n",
          nv, nf);
  for (const Vec3 &v : mesh.vertices) {
    const Vec3 x = v + shift;
    fprintf(fp, "%.10g %.10g %.10g\n", x[0], x[1], x[2]);
  }
  fprintf(fp, "</DataArray>\n</Points>\n<CellData Scalars=\"%s\">\n",
          cells.empty() ? "" : cells[0].name.c_str());
  for (const CellArray &c : cells) {
    fprintf(fp, "<DataArray type=\"%s\" Name=\"%s\" format=\"ascii\">\n",
            c.integer ? "Int32" : "Float64", c.name.c_str());
    for (int f = 0; f < nf; f++) {
      const double v = (*c.values)[f];
      if (c.integer)
        fprintf(fp, "%d\n", (int) std::lround(v));
      else
        fprintf(fp, "%.10g\n", v);
    }
    fprintf(fp, "</DataArray>\n");
  }
  fprintf(fp, "</CellData>\n<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" "
              "format=\"ascii\">\n");
  for (const auto &t : mesh.faces) fprintf(fp, "%d %d %d\n", t[0], t[1], t[2]);
  fprintf(fp, "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (int f = 0; f < nf; f++) fprintf(fp, "%d\n", 3 * (f + 1));
  fprintf(fp, "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  const bool written = !ferror(fp);    // a full disk shows here or in the last flush
  return fclose(fp) == 0 && written;
}

}    // namespace TLSPH
