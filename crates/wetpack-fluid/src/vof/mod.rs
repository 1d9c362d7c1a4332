//! Volume of fluid (paper eq. 5): the colour c in [0, 1] (c = 1 is phase 1, the invading
//! fluid) is carried by the flow with a geometric, conservative scheme: the interface in each
//! cut cell is a plane (PLIC, [`plic`]) with a Mixed-Youngs-Centred normal ([`normal`]), and
//! the fluxes through the faces are the exact volumes of phase 1 swept through them, one
//! direction at a time with the Weymouth-Yue correction ([`advect`]). Ghost cells carry the
//! contact angle of the walls ([`contact`]), masked solids and grains ([`solid`]); what the
//! ghost of a grain puts into the fluid is taken back ([`spill`]).

pub mod advect;
pub mod contact;
pub mod normal;
pub mod plic;
pub mod solid;
pub mod spill;
