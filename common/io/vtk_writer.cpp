#include "common/io/vtk_writer.hpp"

#include "common/core/columns.hpp"
#include "common/core/error.hpp"
#include "common/core/fileutil.hpp"

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkTypeUInt64Array.h>
#include <vtkTypeUInt8Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>

namespace sph {

namespace {

template <class Arr, class T>
vtkSmartPointer<vtkDataArray> make_array(const std::string& name, const ColumnVec<T>& v) {
  auto a = vtkSmartPointer<Arr>::New();
  a->SetName(name.c_str());
  a->SetNumberOfComponents(1);
  a->SetNumberOfTuples(static_cast<vtkIdType>(v.size()));
  if (!v.empty()) std::memcpy(a->GetPointer(0), v.data(), v.size() * sizeof(T));
  return a;
}

vtkSmartPointer<vtkDataArray> column_array(const ParticleStore::Column& c) {
  switch (c.type) {
  case ColumnType::f64:
    return make_array<vtkDoubleArray>(c.name, std::get<ColumnVec<double>>(c.data));
  case ColumnType::i32:
    return make_array<vtkTypeInt32Array>(c.name, std::get<ColumnVec<std::int32_t>>(c.data));
  case ColumnType::u64:
    return make_array<vtkTypeUInt64Array>(c.name, std::get<ColumnVec<std::uint64_t>>(c.data));
  case ColumnType::u8:
    return make_array<vtkTypeUInt8Array>(c.name, std::get<ColumnVec<std::uint8_t>>(c.data));
  }
  return nullptr;
}

bool all_f64(const ParticleStore& ps, std::initializer_list<const char*> names) {
  for (const char* n : names)
    if (!ps.has(n) || ps.column(n).type != ColumnType::f64) return false;
  return true;
}

vtkSmartPointer<vtkStringArray> string_array(const char* name, const std::vector<std::string>& v) {
  auto a = vtkSmartPointer<vtkStringArray>::New();
  a->SetName(name);
  a->SetNumberOfValues(static_cast<vtkIdType>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    a->SetValue(static_cast<vtkIdType>(i), v[i]);
  return a;
}

/// Collects VTK error messages of one object instead of printing them.
struct ErrorSink {
  std::string messages;
  static void on_error(vtkObject*, unsigned long, void* client, void* call) {
    auto* self = static_cast<ErrorSink*>(client);
    if (!self->messages.empty()) self->messages += "; ";
    self->messages += call ? static_cast<const char*>(call) : "unknown VTK error";
  }
};

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char ch : s) {
    switch (ch) {
    case '&':
      o += "&amp;";
      break;
    case '<':
      o += "&lt;";
      break;
    case '>':
      o += "&gt;";
      break;
    case '"':
      o += "&quot;";
      break;
    case '\'':
      o += "&apos;";
      break;
    default:
      o += ch;
    }
  }
  return o;
}

/// The XML writer, told to write to a stream we own (the member is protected in VTK 9.1).
class StreamWriter : public vtkXMLUnstructuredGridWriter {
public:
  static StreamWriter* New();
  vtkTypeMacro(StreamWriter, vtkXMLUnstructuredGridWriter);
  void UseStream(std::ostream* os) { this->Stream = os; }
};
vtkStandardNewMacro(StreamWriter);

} // namespace

void write_vtu(const std::string& path, const ParticleStore& ps) {
  if (!all_f64(ps, {col::x, col::y, col::z}))
    throw RuntimeFailure("cannot write VTK file '" + path + "': f64 columns x, y, z are required");
  const auto n = static_cast<vtkIdType>(ps.size());
  const double* x = ps.f64(col::x);
  const double* y = ps.f64(col::y);
  const double* z = ps.f64(col::z);
  std::set<std::string> used = {col::x, col::y, col::z};

  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(n);
  auto* pd = vtkDoubleArray::SafeDownCast(pts->GetData());
  double* p = pd->GetPointer(0);
  for (vtkIdType i = 0; i < n; ++i) {
    p[3 * i] = x[i];
    p[3 * i + 1] = y[i];
    p[3 * i + 2] = z[i];
  }
  grid->SetPoints(pts);

  vtkNew<vtkIdTypeArray> offsets, conn;
  offsets->SetNumberOfValues(n + 1);
  conn->SetNumberOfValues(n);
  for (vtkIdType i = 0; i < n; ++i) {
    offsets->SetValue(i, i);
    conn->SetValue(i, i);
  }
  offsets->SetValue(n, n);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, conn);
  grid->SetCells(VTK_VERTEX, cells);

  vtkPointData* out = grid->GetPointData();
  auto vector3 = [&](const char* name, auto&& value) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfComponents(3);
    a->SetNumberOfTuples(n);
    double* v = a->GetPointer(0);
    for (vtkIdType i = 0; i < n; ++i)
      value(i, v + 3 * i);
    out->AddArray(a);
  };
  if (all_f64(ps, {col::vx, col::vy, col::vz})) {
    const double *vx = ps.f64(col::vx), *vy = ps.f64(col::vy), *vz = ps.f64(col::vz);
    vector3("velocity", [&](vtkIdType i, double* v) {
      v[0] = vx[i];
      v[1] = vy[i];
      v[2] = vz[i];
    });
    out->SetActiveVectors("velocity");
    used.insert({col::vx, col::vy, col::vz});
  }
  if (all_f64(ps, {col::x0, col::y0, col::z0})) {
    const double *x0 = ps.f64(col::x0), *y0 = ps.f64(col::y0), *z0 = ps.f64(col::z0);
    vector3("displacement", [&](vtkIdType i, double* v) {
      v[0] = x[i] - x0[i];
      v[1] = y[i] - y0[i];
      v[2] = z[i] - z0[i];
    });
    used.insert({col::x0, col::y0, col::z0});
  }
  if (all_f64(ps, {col::sxx, col::syy, col::szz, col::sxy, col::sxz, col::syz})) {
    const double *sxx = ps.f64(col::sxx), *syy = ps.f64(col::syy), *szz = ps.f64(col::szz);
    const double *sxy = ps.f64(col::sxy), *sxz = ps.f64(col::sxz), *syz = ps.f64(col::syz);
    vtkNew<vtkDoubleArray> a;
    a->SetName("von_mises");
    a->SetNumberOfTuples(n);
    double* v = a->GetPointer(0);
    for (vtkIdType i = 0; i < n; ++i) {
      double ss = sxx[i] * sxx[i] + syy[i] * syy[i] + szz[i] * szz[i] +
                  2.0 * (sxy[i] * sxy[i] + sxz[i] * sxz[i] + syz[i] * syz[i]);
      v[i] = std::sqrt(1.5 * ss);
    }
    out->AddArray(a);
  }
  for (const auto& c : ps.columns()) {
    if (used.count(c.name)) continue;
    if (c.name == "velocity" || c.name == "displacement" || c.name == "von_mises") continue;
    out->AddArray(column_array(c));
  }

  vtkFieldData* fd = grid->GetFieldData();
  vtkNew<vtkDoubleArray> tv;
  tv->SetName("TimeValue");
  tv->InsertNextValue(ps.meta.time);
  fd->AddArray(tv);
  vtkNew<vtkTypeInt64Array> st;
  st->SetName("step");
  st->InsertNextValue(ps.meta.step);
  fd->AddArray(st);
  fd->AddArray(string_array("body_names", ps.meta.body_names));
  fd->AddArray(string_array("material_names", ps.meta.material_names));

  // VTK writes to our own stream: a file that cannot be opened is reported here, without
  // VTK printing pipeline errors.
  std::string tmp = temp_name(path);
  std::ofstream os(tmp, std::ios::binary | std::ios::trunc);
  if (!os) {
    std::string why = std::strerror(errno);
    throw RuntimeFailure("cannot write VTK file '" + path + "': cannot create '" + tmp +
                         "': " + why);
  }
  ErrorSink sink;
  vtkNew<vtkCallbackCommand> cb;
  cb->SetCallback(&ErrorSink::on_error);
  cb->SetClientData(&sink);
  vtkNew<StreamWriter> w;
  w->AddObserver(vtkCommand::ErrorEvent, cb);
  w->UseStream(&os);
  w->SetInputData(grid);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  w->SetCompressorTypeToLZ4();
  w->SetHeaderTypeToUInt64();
  int ok = w->Write();
  os.flush();
  bool stream_ok = static_cast<bool>(os);
  os.close();
  if (ok != 1 || w->GetErrorCode() != 0 || !sink.messages.empty() || !stream_ok || os.fail()) {
    std::remove(tmp.c_str());
    throw RuntimeFailure("cannot write VTK file '" + path + "'" +
                         (sink.messages.empty() ? std::string(": write failed (disk full?)")
                                                : ": " + sink.messages));
  }
  commit_temp(tmp, path);
}

void write_pvd(const std::string& path,
               const std::vector<std::pair<double, std::string>>& time_and_relative_file) {
  std::string s = "<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                  "  <Collection>\n";
  char t[40];
  for (const auto& [time, file] : time_and_relative_file) {
    if (!std::isfinite(time))
      throw RuntimeFailure("cannot write '" + path + "': non-finite time for '" + file + "'");
    // Shortest text that reads back as the same double.
    auto r = std::to_chars(t, t + sizeof t, time);
    s += "    <DataSet timestep=\"";
    s.append(t, r.ptr);
    s += "\" group=\"\" part=\"0\" file=\"" + xml_escape(file) + "\"/>\n";
  }
  s += "  </Collection>\n</VTKFile>\n";
  write_text_atomic(path, s);
}

} // namespace sph
