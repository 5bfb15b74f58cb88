//! The parts of the fast Hill stability ([`crate::reduced::ReducedModel::stability`]): the Hill pencil on a
//! basis in block form ([`HillPencil`], with the contact terms of the elements that take part, [`Contacts`]),
//! its Woodbury factor at a real shift ([`WoodburyFactor`](woodbury::WoodburyFactor)) and the shift-invert
//! operator with the search of the fundamental strip ([`ShiftInvert`]), all after Krack & Gross ch. 5.2.

mod pencil;
mod shift_invert;
mod woodbury;

pub(crate) use pencil::{Contacts, HarmonicMatrices, HillPencil};
pub(crate) use shift_invert::ShiftInvert;
