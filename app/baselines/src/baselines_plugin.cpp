// The entry point of the plugin vssga_baselines.so: tune (algorithm_choice.cpp) dlopens it
// when a run names a pagmo algorithm and calls this to install the starter.
#include "vssga/app/baselines/pagmo_baselines.hpp"

extern "C" __attribute__((visibility("default"))) void vssga_register_baselines() {
  vssga::app::register_pagmo_baselines();
}
