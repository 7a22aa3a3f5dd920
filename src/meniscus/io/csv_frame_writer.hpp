#pragma once
// Plain-text frames for scripts (pandas, numpy.loadtxt): one owned particle per row, numbers
// with 17 significant digits so a double read back is the double written.
//
// Header, 2D: id,x,y,vx,vy,density,pressure,surface,curvature,nx,ny,exposure
//         3D: id,x,y,z,vx,vy,vz,density,pressure,surface,curvature,nx,ny,nz,exposure
#include <filesystem>
#include <string>

#include "meniscus/core/particles.hpp"

namespace meniscus {

template <int Dim>
std::string csv_frame(const ParticleStore<Dim>& store);

// csv_frame written atomically; IoError on failure.
template <int Dim>
void write_csv_frame(const std::filesystem::path& path, const ParticleStore<Dim>& store);

}  // namespace meniscus
