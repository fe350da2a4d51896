/* jawsim: simulation of the human masticatory system. Include this. */
#ifndef JAWSIM_H
#define JAWSIM_H
#include "articulate.h"
#include "bolus.h"
#include "collide.h"
#include "condylar_path.h"
#include "contact.h"
#include "curve.h"
#include "envelope.h"
#include "error.h"
#include "export.h"
#include "kinematics.h"
#include "mesh.h"
#include "model.h"
#include "muscle.h"
#include "output.h"
#include "patient.h"
#include "proximity.h"
#include "sim.h"
#include "tmj.h"
#define JAWSIM_VERSION "0.1.0"
#endif
