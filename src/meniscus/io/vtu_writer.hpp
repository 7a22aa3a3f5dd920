#pragma once
// ParaView frames: VTK XML UnstructuredGrid (.vtu), one VTK_VERTEX cell per owned particle so
// every ParaView representation (Points, Surface, Point Gaussian) shows them.
//
// Layout: version 1.0, header_type UInt64, little-endian, all arrays raw in one AppendedData
// block (each array preceded by its UInt64 byte count). FieldData holds TimeValue (read by
// ParaView as the frame time), Step, and provenance strings (MeniscusVersion, GitRevision,
// BuildType, CaseName), repeated in an XML comment for people reading the header.
#include <filesystem>
#include <string>

#include "meniscus/core/particles.hpp"

namespace meniscus {

struct FrameInfo {
  double time = 0.0;  // simulated seconds
  long step = 0;
  std::string case_name;
};

// The whole .vtu file. Point data: velocity (m/s), density (kg/m^3), pressure (Pa), surface
// (UInt8 flag), normal, curvature (1/m), force = mass * acceleration (N), body_force (surface
// force density, N/m^dim), id (Int64). Vectors always have 3 components (z = 0 in 2D).
template <int Dim>
std::string vtu_document(const ParticleStore<Dim>& store, const FrameInfo& info);

// vtu_document written atomically; IoError on failure.
template <int Dim>
void write_vtu(const std::filesystem::path& path, const ParticleStore<Dim>& store,
               const FrameInfo& info);

}  // namespace meniscus
