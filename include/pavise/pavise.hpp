#pragma once
//! @file pavise.hpp
//! Umbrella header: the whole public runtime API (the CTMP internals in pavise/ctmp/ come with planner.hpp; the
//! committed tables are declared in pavise/tables.hpp, target pavise::tables).

#include <pavise/assert.hpp>
#include <pavise/blocker.hpp>
#include <pavise/direct_goals.hpp>
#include <pavise/estimator.hpp>
#include <pavise/fixed_vector.hpp>
#include <pavise/ik.hpp>
#include <pavise/kinematics.hpp>
#include <pavise/landing.hpp>
#include <pavise/mirror.hpp>
#include <pavise/motion_check.hpp>
#include <pavise/planner.hpp>
#include <pavise/portable_math.hpp>
#include <pavise/quartic.hpp>
#include <pavise/retiming.hpp>
#include <pavise/robot.hpp>
#include <pavise/status.hpp>
#include <pavise/table.hpp>
#include <pavise/trajectory.hpp>
#include <pavise/types.hpp>
#include <pavise/version.hpp>
