#include <doctest/doctest.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "helpers.hpp"

using namespace raycontact;

namespace {

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
}

std::string base64(const std::string& in) {
  static const char* tbl = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const unsigned b0 = (unsigned char)in[i], b1 = i + 1 < in.size() ? (unsigned char)in[i + 1] : 0,
                   b2 = i + 2 < in.size() ? (unsigned char)in[i + 2] : 0;
    out += tbl[b0 >> 2];
    out += tbl[((b0 & 3) << 4) | (b1 >> 4)];
    out += i + 1 < in.size() ? tbl[((b1 & 15) << 2) | (b2 >> 6)] : '=';
    out += i + 2 < in.size() ? tbl[b2 & 63] : '=';
  }
  return out;
}

template <class V>
std::string with_header(const std::vector<V>& v) {
  std::string s(4, '\0');
  const std::uint32_t n = std::uint32_t(v.size() * sizeof(V));
  std::memcpy(s.data(), &n, 4);
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(V));
  return s;
}

// A unit square as two triangles, the reference for every reader.
const std::vector<float> square_points = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
const std::vector<std::int32_t> square_conn = {0, 1, 2, 0, 2, 3};
const std::vector<std::int64_t> square_off = {3, 6};

std::string vtp_document(const std::string& points, const std::string& conn, const std::string& off,
                         const std::string& appended = "") {
  return "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" "
         "byte_order=\"LittleEndian\" "
         "header_type=\"UInt32\">\n<PolyData>\n<Piece NumberOfPoints=\"4\" NumberOfVerts=\"0\" "
         "NumberOfLines=\"0\" "
         "NumberOfStrips=\"0\" "
         "NumberOfPolys=\"2\">\n<PointData></PointData><CellData></CellData>\n<Points>\n" +
         points + "\n</Points>\n<Polys>\n" + conn + "\n" + off +
         "\n</Polys>\n</Piece>\n</PolyData>\n" + appended + "</VTKFile>\n";
}

void check_square(const TriangleMesh<double>& m) {
  CHECK(m.vertex_count() == 4);
  REQUIRE(m.face_count() == 2);
  CHECK(m.areas()[0] + m.areas()[1] == doctest::Approx(1.0));
  CHECK(m.normals()[0].z == doctest::Approx(1.0));
}

}  // namespace

TEST_CASE("STL: binary and ASCII round trip, welding, unit scale, 'solid' header on binary") {
  const auto mesh = test::random_surface<double>(3, 12);
  write_stl(test::tmp("rt.stl"), mesh);
  const auto back = read_stl<double>(test::tmp("rt.stl"));
  CHECK(back.vertex_count() == mesh.vertex_count());  // welded back to the shared vertices
  CHECK(back.face_count() == mesh.face_count());
  CHECK(back.areas()[7] == doctest::Approx(mesh.areas()[7]).epsilon(1e-5));
  const auto mm = read_stl<double>(test::tmp("rt.stl"), ReadOptions{1e-3});
  CHECK(mm.areas()[7] == doctest::Approx(mesh.areas()[7] * 1e-6).epsilon(1e-5));

  // Binary file whose header starts with "solid" (SolidWorks and others write these).
  std::string bytes = detail::read_file_bytes(test::tmp("rt.stl"));
  std::memcpy(bytes.data(), "solid binary-but-says-solid", 27);
  write_bytes(test::tmp("solid_binary.stl"), bytes);
  CHECK(read_stl<double>(test::tmp("solid_binary.stl")).face_count() == mesh.face_count());

  const std::string ascii =
      "solid square exported by a tool with a long name\n"
      " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n  "
      "endloop\n endfacet\n"
      " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 1 0\n   vertex 0 1 0e0\n  "
      "endloop\n endfacet\n"
      "endsolid square\n";
  write_bytes(test::tmp("ascii.stl"), ascii);
  check_square(read_stl<double>(test::tmp("ascii.stl")));
}

TEST_CASE("STL: bad input gives errors that name the file and the line or count") {
  write_bytes(test::tmp("empty.stl"), "");
  CHECK(test::error_of([] {
          (void)read_stl<double>(test::tmp("empty.stl"));
        }).find("empty.stl: empty file") != std::string::npos);
  CHECK(test::error_of([] {
          (void)read_stl<double>(test::tmp("missing-file.stl"));
        }).find("cannot open") != std::string::npos);
  write_bytes(test::tmp("short.stl"), std::string(60, 'x'));
  CHECK(test::error_of([] { (void)read_stl<double>(test::tmp("short.stl")); }).find("too short") !=
        std::string::npos);

  std::string bytes = detail::read_file_bytes(test::tmp("rt.stl"));
  write_bytes(test::tmp("truncated.stl"), bytes.substr(0, bytes.size() - 17));
  CHECK(test::error_of([] {
          (void)read_stl<double>(test::tmp("truncated.stl"));
        }).find("truncated or corrupt") != std::string::npos);
  std::string huge = bytes;  // a count near 2^32 must not be allocated
  const std::uint32_t count = 0xFFFFFFF0u;
  std::memcpy(huge.data() + 80, &count, 4);
  write_bytes(test::tmp("huge_count.stl"), huge);
  CHECK(test::error_of([] {
          (void)read_stl<double>(test::tmp("huge_count.stl"));
        }).find("4294967280 triangles") != std::string::npos);

  write_bytes(test::tmp("badnum.stl"),
              "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0.5.3 0\nvertex 1 1 "
              "0\nendloop\nendfacet\nendsolid\n");
  CHECK(test::error_of([] {
          (void)read_stl<double>(test::tmp("badnum.stl"));
        }).find("badnum.stl:5: ASCII STL: malformed number '0.5.3'") != std::string::npos);
  write_bytes(test::tmp("noendloop.stl"),
              "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 "
              "0\nendfacet\nendsolid\n");
  CHECK(test::error_of([] { (void)read_stl<double>(test::tmp("noendloop.stl")); }).find(":7:") !=
        std::string::npos);
  write_bytes(test::tmp("nan.stl"),
              "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 1 1 "
              "0\nendloop\nendfacet\nendsolid\n");
  CHECK(test::error_of([] {
          (void)read_stl<double>(test::tmp("nan.stl"));
        }).find("triangle 0 has a non-finite") != std::string::npos);
  // mesh-info can still load it, to report it.
  CHECK(read_stl<double>(test::tmp("nan.stl"), ReadOptions{1.0, true}).face_count() == 1);
}

TEST_CASE("OBJ: quads and n-gons triangulated, negative indices, errors name the line") {
  write_bytes(test::tmp("quad.obj"),
              "# square\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1 4//1\n");
  check_square(read_obj<double>(test::tmp("quad.obj")));
  write_bytes(test::tmp("neg.obj"),
              "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf -4/1 -3/2 -2/3\nf 1 3 4\n");
  check_square(read_mesh<double>(test::tmp("neg.obj")));
  write_bytes(test::tmp("range.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 1 2 9\n");
  CHECK(test::error_of([] {
          (void)read_obj<double>(test::tmp("range.obj"));
        }).find("range.obj:5: OBJ: face index 9 out of range") != std::string::npos);
  write_bytes(test::tmp("zero.obj"), "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n");
  CHECK(test::error_of([] { (void)read_obj<double>(test::tmp("zero.obj")); }).find(":4:") !=
        std::string::npos);
  CHECK(test::error_of([] {
          (void)read_mesh<double>(test::tmp("x.ply"));
        }).find("unknown mesh format") != std::string::npos);
}

TEST_CASE("VTP: ascii, inline binary, appended raw and base64; the writer's output reads back") {
  const std::string ascii_pts =
      "<DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 1 1 0 0 1 "
      "0</DataArray>";
  const std::string ascii_conn =
      "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 0 2 3</DataArray>";
  const std::string ascii_off =
      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">3 6</DataArray>";
  write_bytes(test::tmp("ascii.vtp"), vtp_document(ascii_pts, ascii_conn, ascii_off));
  check_square(read_vtp<double>(test::tmp("ascii.vtp")));

  auto binary_array = [](const std::string& attrs, const std::string& payload) {
    return "<DataArray " + attrs + " format=\"binary\">\n" + base64(payload) + "\n</DataArray>";
  };
  write_bytes(
      test::tmp("binary.vtp"),
      vtp_document(
          binary_array("type=\"Float32\" NumberOfComponents=\"3\"", with_header(square_points)),
          binary_array("type=\"Int32\" Name=\"connectivity\"", with_header(square_conn)),
          binary_array("type=\"Int64\" Name=\"offsets\"", with_header(square_off))));
  check_square(read_vtp<double>(test::tmp("binary.vtp")));

  // Appended raw: offsets count bytes after '_'; header + data per array.
  const std::string p = with_header(square_points), c = with_header(square_conn),
                    o = with_header(square_off);
  auto appended = [](const std::string& attrs, std::size_t off) {
    return "<DataArray " + attrs + " format=\"appended\" offset=\"" + std::to_string(off) + "\"/>";
  };
  const std::string raw_doc =
      vtp_document(appended("type=\"Float32\" NumberOfComponents=\"3\"", 0),
                   appended("type=\"Int32\" Name=\"connectivity\"", p.size()),
                   appended("type=\"Int64\" Name=\"offsets\"", p.size() + c.size()),
                   "<AppendedData encoding=\"raw\">\n_" + p + c + o + "\n</AppendedData>\n");
  write_bytes(test::tmp("raw.vtp"), raw_doc);
  check_square(read_vtp<double>(test::tmp("raw.vtp")));

  const std::string bp = base64(p), bc = base64(c), bo = base64(o);
  write_bytes(
      test::tmp("b64.vtp"),
      vtp_document(appended("type=\"Float32\" NumberOfComponents=\"3\"", 0),
                   appended("type=\"Int32\" Name=\"connectivity\"", bp.size()),
                   appended("type=\"Int64\" Name=\"offsets\"", bp.size() + bc.size()),
                   "<AppendedData encoding=\"base64\">\n_" + bp + bc + bo + "\n</AppendedData>\n"));
  check_square(read_vtp<double>(test::tmp("b64.vtp")));

  // Bad input.
  write_bytes(
      test::tmp("badoff.vtp"),
      vtp_document(appended("type=\"Float32\" NumberOfComponents=\"3\"", 3),
                   appended("type=\"Int32\" Name=\"connectivity\"", p.size()),
                   appended("type=\"Int64\" Name=\"offsets\"", p.size() + c.size()),
                   "<AppendedData encoding=\"raw\">\n_" + p + c + o + "\n</AppendedData>\n"));
  CHECK(test::error_of([] {
          (void)read_vtp<double>(test::tmp("badoff.vtp"));
        }).find("header says") != std::string::npos);
  write_bytes(test::tmp("trunc64.vtp"),
              vtp_document(binary_array("type=\"Float32\" NumberOfComponents=\"3\"",
                                        with_header(square_points))
                                   .substr(0, 80) +
                               "</DataArray>",
                           ascii_conn, ascii_off));
  CHECK(test::error_of([] { (void)read_vtp<double>(test::tmp("trunc64.vtp")); }).find("base64") !=
        std::string::npos);
  std::string z = vtp_document(ascii_pts, ascii_conn, ascii_off);
  z.replace(z.find("header_type"), 0, "compressor=\"vtkZLibDataCompressor\" ");
  write_bytes(test::tmp("zlib.vtp"), z);
  CHECK(test::error_of([] {
          (void)read_vtp<double>(test::tmp("zlib.vtp"));
        }).find("uncompressed") != std::string::npos);
  write_bytes(
      test::tmp("enc.vtp"),
      vtp_document(
          ascii_pts, ascii_conn,
          "<DataArray type=\"Int64\" Name=\"offsets\" format=\"uuencode\">3 6</DataArray>"));
  CHECK(test::error_of([] {
          (void)read_vtp<double>(test::tmp("enc.vtp"));
        }).find("unknown format") != std::string::npos);
  write_bytes(test::tmp("range.vtp"),
              vtp_document(ascii_pts,
                           "<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 "
                           "0 2 7</DataArray>",
                           ascii_off));
  CHECK(test::error_of([] {
          (void)read_vtp<double>(test::tmp("range.vtp"));
        }).find("references point 7") != std::string::npos);

  // Writer -> reader round trip with cell arrays.
  const auto mesh = test::random_surface<double>(2, 6);
  std::vector<double> pressure(mesh.face_count(), 1.5);
  write_vtp(test::tmp("out.vtp"), mesh, {{"pressure", pressure, 1}});
  const auto back = read_vtp<double>(test::tmp("out.vtp"));
  CHECK(back.face_count() == mesh.face_count());
  CHECK(back.vertices()[5].x == mesh.vertices()[5].x);  // max_digits10: exact
  CHECK(detail::read_file_bytes(test::tmp("out.vtp")).find("Name=\"pressure\"") !=
        std::string::npos);
}

TEST_CASE("write_vtp_lines: polylines with per-line arrays as VTK PolyData Lines") {
  const std::string path = test::tmp("lines.vtp");
  write_vtp_lines(path, {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{0, 0, 1}, {0, 0, 2}}},
                  {{"force_N", {10.5, 20.25}, 1}});
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  CHECK(s.find("NumberOfPoints=\"5\" NumberOfLines=\"2\"") != std::string::npos);
  CHECK(s.find("Name=\"connectivity\" format=\"ascii\">\n0 1 2\n3 4\n</DataArray>") != std::string::npos);
  CHECK(s.find("Name=\"offsets\" format=\"ascii\">\n3\n5\n</DataArray>") != std::string::npos);
  CHECK(s.find("Name=\"force_N\" NumberOfComponents=\"1\" format=\"ascii\">\n10.5\n20.25\n") != std::string::npos);
  // A per-line array of the wrong length is refused, naming it.
  CHECK(test::error_of([&] { write_vtp_lines(path, {{{0, 0, 0}, {1, 0, 0}}}, {{"strain", {1, 2}, 1}}); })
            .find("cell array 'strain'") != std::string::npos);
  // Per-point arrays (JAM's line files colour by point data): one value per point, in order.
  write_vtp_lines(path, {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}}, {}, {{"total_force", {3, 4, 5}, 1}});
  std::ifstream in2(path);
  std::stringstream text2;
  text2 << in2.rdbuf();
  CHECK(text2.str().find("<PointData>\n<DataArray type=\"Float64\" Name=\"total_force\" "
                         "NumberOfComponents=\"1\" format=\"ascii\">\n3\n4\n5\n</DataArray>\n</PointData>") !=
        std::string::npos);
  CHECK(test::error_of([&] { write_vtp_lines(path, {{{0, 0, 0}, {1, 0, 0}}}, {}, {{"f", {1}, 1}}); })
            .find("point array 'f' has 1 values for 2 points") != std::string::npos);
}

TEST_CASE("boundary_edges: an open grid's rim, none on a closed surface, skipped faces") {
  // A 3 x 2 grid of quads split into triangles: its rim has 2 (3 + 2) = 10 edges.
  const auto grid = make_height_field<double>(0, 3, 0, 2, 3, 2, [](double, double) { return 0.0; });
  const auto rim = boundary_edges(grid);
  CHECK(rim.size() == 10);
  for (const auto& e : rim) CHECK(e[0] < e[1]);
  CHECK(std::is_sorted(rim.begin(), rim.end()));
  // A tetrahedron is closed.
  const std::vector<std::array<std::uint32_t, 3>> tet{{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}};
  CHECK(boundary_edges(tet).empty());
  // Leaving one face out opens its three edges.
  const std::vector<char> skip{1, 0, 0, 0};
  CHECK(boundary_edges(tet, &skip).size() == 3);
}
