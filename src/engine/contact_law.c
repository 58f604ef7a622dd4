#include "engine/contact_law.h"

#include "rollcd/rollcd.h"

double rcdContactLaw_RollingLever(rcdRollingLever lever, double radius_i, double radius_j) {
    return rcdLaw_lever(lever, radius_i, radius_j);
}
