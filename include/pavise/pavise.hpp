#pragma once
//! @file pavise.hpp
//! Umbrella header: the whole public runtime API.

#include <pavise/version.hpp>
#include <pavise/status.hpp>
#include <pavise/assert.hpp>
#include <pavise/fixed_vector.hpp>
#include <pavise/types.hpp>
#include <pavise/quartic.hpp>
#include <pavise/landing.hpp>
#include <pavise/robot.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/ik.hpp>
#include <pavise/lattice.hpp>
#include <pavise/greedy_search.hpp>
#include <pavise/table.hpp>
#include <pavise/trajectory.hpp>
#include <pavise/motion_check.hpp>
#include <pavise/planner.hpp>
