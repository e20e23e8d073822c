"""Real middleware behind the `Transport` seam (§7.3): Zenoh, its wire format and key
space, Lamport clocks, and a fault layer any transport can take."""
