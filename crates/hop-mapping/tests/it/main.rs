//! Integration tests of the mapping layer: the map update, the repair against a construction from
//! scratch (edge for edge), and the mapping executive.

mod map;
mod repair;
