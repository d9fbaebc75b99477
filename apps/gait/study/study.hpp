#pragma once
/// Studies of the gait cycle: a base knee and a manifest of varied parameters (manifest.hpp),
/// sampled once into a variants table at plan time; each variant is one cycle on a copy of the
/// base model with its values applied, written atomically into STUDY/runs/I/; collect joins the
/// runs into one table, long-format curves, bands and a rank-correlation sensitivity table.
/// A variant's result depends only on the base knee and its row of the table (no state is
/// carried between variants), so it is bit-identical alone, in a chunk, locally or on a cluster.
///
/// The study's rooms: base.hpp (the base knee, a variant's model), variants.hpp (the table, the
/// study folder), plan.hpp, run.hpp (run, status, lockstep), collect.hpp; manifest.hpp and
/// sampler.hpp (the manifest), cli.hpp (the command line).
#include "base.hpp"
#include "collect.hpp"
#include "plan.hpp"
#include "run.hpp"
#include "variants.hpp"
