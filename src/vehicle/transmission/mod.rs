//! The HMPT500-3 as a linear gear network (being built)
