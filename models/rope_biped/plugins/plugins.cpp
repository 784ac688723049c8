// The plugins of models/rope_biped, one library: the models rope_biped and floating_base and the
// contact terms.
#include <belay/plugin/plugin.hpp>

#include "belay/models/contact_terms.hpp"
#include "belay/models/floating_base.hpp"

BELAY_PLUGIN(belay::ocp::Model, belay::models::RopeBiped, .name = "rope_biped", .version = "1.0.0",
             .doc = belay::models::model_doc("rope_biped"),
             .schema = &belay::models::RopeBiped::schema)
BELAY_PLUGIN(belay::ocp::Model, belay::models::FloatingBase, .name = "floating_base",
             .version = "1.0.0", .doc = belay::models::model_doc("floating_base"),
             .schema = &belay::models::FloatingBase::schema)

BELAY_PLUGIN(belay::ocp::Term, belay::models::Underactuation, .name = "underactuation",
             .version = "1.0.0", .doc = belay::models::contact_term_doc("underactuation"),
             .schema = &belay::models::Underactuation::schema)
BELAY_PLUGIN(belay::ocp::Term, belay::models::TorqueBounds, .name = "torque_bounds",
             .version = "1.0.0", .doc = belay::models::contact_term_doc("torque_bounds"),
             .schema = &belay::models::TorqueBounds::schema)
BELAY_PLUGIN(belay::ocp::Term, belay::models::RopePullOnly, .name = "rope_pull_only",
             .version = "1.0.0", .doc = belay::models::contact_term_doc("rope_pull_only"),
             .schema = &belay::models::RopePullOnly::schema)
BELAY_PLUGIN(belay::ocp::Term, belay::models::PointFixed, .name = "point_fixed", .version = "1.0.0",
             .doc = belay::models::contact_term_doc("point_fixed"),
             .schema = &belay::models::PointFixed::schema)
BELAY_PLUGIN(belay::ocp::Term, belay::models::ContactSurface, .name = "contact_surface",
             .version = "1.0.0", .doc = belay::models::contact_term_doc("contact_surface"),
             .schema = &belay::models::ContactSurface::schema)
BELAY_PLUGIN(belay::ocp::Term, belay::models::NoSlip, .name = "no_slip", .version = "1.0.0",
             .doc = belay::models::contact_term_doc("no_slip"),
             .schema = &belay::models::NoSlip::schema)
BELAY_PLUGIN(belay::ocp::Term, belay::models::FrictionCone, .name = "friction_cone",
             .version = "1.0.0", .doc = belay::models::contact_term_doc("friction_cone"),
             .schema = &belay::models::FrictionCone::schema)
BELAY_PLUGIN(belay::ocp::Term, belay::models::NoForce, .name = "no_force", .version = "1.0.0",
             .doc = belay::models::contact_term_doc("no_force"),
             .schema = &belay::models::NoForce::schema)
BELAY_PLUGIN(belay::ocp::Term, belay::models::WorkspaceBox, .name = "workspace_box",
             .version = "1.0.0", .doc = belay::models::contact_term_doc("workspace_box"),
             .schema = &belay::models::WorkspaceBox::schema)
