#pragma once
// The particle store in a checkpoint: every field of ParticleStore::for_each_field as raw bytes,
// so that a restored store is bitwise the one that was saved (derived fields included: the
// next step reads them before it recomputes them).
#include <string>

#include "meniscus/core/particles.hpp"
#include "meniscus/io/checkpoint.hpp"

namespace meniscus {

// Adds the fields "particles.<name>" and the header entries "particles" and "owned".
template <int Dim>
void add_store_fields(const ParticleStore<Dim>& store, Checkpoint& checkpoint);

// The store saved by add_store_fields. CheckpointError (naming `source`) if a field is missing,
// has the wrong element size or count, or holds values no run produces (non-finite position,
// velocity or density, a mass or density that is not positive, a surface flag other than 0/1,
// a body index outside [0, bodies)).
template <int Dim>
ParticleStore<Dim> restore_store_fields(const Checkpoint& checkpoint, const std::string& source,
                                        int bodies);

}  // namespace meniscus
