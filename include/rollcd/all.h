/* Every public header of rollcd: the engine (rollcd.h), sample preparation
 * and the shear protocol (lab.h), the shear test's measurements
 * (experiment.h), the analysis, configuration files, snapshots and
 * checkpoints, VTK, stored contact problems, figures, and the version.
 * Link with `pkg-config --cflags --libs rollcd` or CMake's
 * find_package(rollcd) and rollcd::rollcd. */
#ifndef ROLLCD_ALL_H
#define ROLLCD_ALL_H

#include "rollcd/version.h"
#include "rollcd/rollcd.h"
#include "rollcd/lab.h"
#include "rollcd/analysis.h"
#include "rollcd/experiment.h"
#include "rollcd/study.h"
#include "rollcd/config.h"
#include "rollcd/snapshot.h"
#include "rollcd/checkpoint.h"
#include "rollcd/vtk.h"
#include "rollcd/problem.h"
#include "rollcd/figures.h"
#include "rollcd/study_figures.h"

#endif
