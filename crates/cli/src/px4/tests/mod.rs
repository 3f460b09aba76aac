//! The PX4 mapping against hand-transcribed PX4 files and hand computations,
//! one file per part of it.

mod export;
mod fixtures;
mod layout;
mod parsing;
mod round_trip;
mod rules;
