// Precompiled once and reused by every mdvae target (see MdvaeTargets.cmake).
#pragma once
#include <torch/torch.h>
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <glog/logging.h>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>
