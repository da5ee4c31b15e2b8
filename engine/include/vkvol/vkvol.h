// Umbrella header for embedding vkvol.
#pragma once

#include "vkvol/camera.h"
#include "vkvol/engine.h"
#include "vkvol/error_target.h"
#include "vkvol/image.h"
#include "vkvol/reference.h"
#include "vkvol/render_settings.h"
#include "vkvol/result.h"
#include "vkvol/scene.h"
#include "vkvol/transfer_function.h"
#include "vkvol/volume.h"
#include "vkvol/volume_io.h"
#include "vkvol/volume_view.h"
#include "vkvol/version.h"
