//! quasi (being built; see the issue tracker)
