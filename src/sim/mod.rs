//! sim (being built; see the issue tracker)
