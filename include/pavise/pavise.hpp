#pragma once
//! @file pavise.hpp
//! Umbrella header: the whole public runtime API.

#include <pavise/version.hpp>
#include <pavise/status.hpp>
#include <pavise/assert.hpp>
#include <pavise/fixed_vector.hpp>
#include <pavise/types.hpp>
