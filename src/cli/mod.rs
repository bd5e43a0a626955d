//! cli (being built; see the issue tracker)
