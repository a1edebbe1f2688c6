#pragma once
// Everything a program that embeds sdfmarch needs.
#include "sdfmarch/builtin.hpp"
#include "sdfmarch/camera.hpp"
#include "sdfmarch/compare.hpp"
#include "sdfmarch/image.hpp"
#include "sdfmarch/memory.hpp"
#include "sdfmarch/render.hpp"
#include "sdfmarch/scenes.hpp"
#include "sdfmarch/settings.hpp"
