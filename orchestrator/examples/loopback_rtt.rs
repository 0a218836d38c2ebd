//! Loopback round trip of one world step's messages over TCP and UDP, for
//! the latency budget of a network bridge in docs/CLUSTER.md.
//!
//! A step sends each agent its lanes' IR readings (7 lanes × 8 f64 = 448
//! bytes) and gets back their motors (7 × 2 f64 = 112 bytes), in lockstep:
//! the next step waits for the answer. This measures that exchange between
//! two threads over 127.0.0.1 — the floor of what a bridge between hosts
//! would add per step, before the wire and the switches.
//!
//! `cargo run --release -p orchestrator --example loopback_rtt [ROUND_TRIPS]`

use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream, UdpSocket};
use std::time::{Duration, Instant};

const REQUEST: usize = 7 * 8 * 8;
const REPLY: usize = 7 * 2 * 8;
const WARM_UP: usize = 1_000;

fn tcp(round_trips: usize) -> std::io::Result<Vec<Duration>> {
    let listener = TcpListener::bind("127.0.0.1:0")?;
    let addr = listener.local_addr()?;
    let server = std::thread::spawn(move || -> std::io::Result<()> {
        let (mut s, _) = listener.accept()?;
        s.set_nodelay(true)?;
        let (mut request, reply) = ([0u8; REQUEST], [1u8; REPLY]);
        for _ in 0..WARM_UP + round_trips {
            s.read_exact(&mut request)?;
            s.write_all(&reply)?;
        }
        Ok(())
    });
    let mut c = TcpStream::connect(addr)?;
    c.set_nodelay(true)?;
    let (request, mut reply) = ([2u8; REQUEST], [0u8; REPLY]);
    let times = timed(round_trips, || {
        c.write_all(&request)?;
        c.read_exact(&mut reply)
    })?;
    server.join().expect("the server thread")?;
    Ok(times)
}

fn udp(round_trips: usize) -> std::io::Result<Vec<Duration>> {
    let server = UdpSocket::bind("127.0.0.1:0")?;
    let client = UdpSocket::bind("127.0.0.1:0")?;
    server.connect(client.local_addr()?)?;
    client.connect(server.local_addr()?)?;
    let echo = std::thread::spawn(move || -> std::io::Result<()> {
        let (mut request, reply) = ([0u8; REQUEST], [1u8; REPLY]);
        for _ in 0..WARM_UP + round_trips {
            server.recv(&mut request)?;
            server.send(&reply)?;
        }
        Ok(())
    });
    let (request, mut reply) = ([2u8; REQUEST], [0u8; REPLY]);
    let times = timed(round_trips, || {
        client.send(&request)?;
        client.recv(&mut reply).map(drop)
    })?;
    echo.join().expect("the echo thread")?;
    Ok(times)
}

/// Times `round_trips` calls of `one` after [`WARM_UP`] untimed ones.
fn timed(
    round_trips: usize,
    mut one: impl FnMut() -> std::io::Result<()>,
) -> std::io::Result<Vec<Duration>> {
    let mut times = Vec::with_capacity(round_trips);
    for i in 0..WARM_UP + round_trips {
        let t = Instant::now();
        one()?;
        if i >= WARM_UP {
            times.push(t.elapsed());
        }
    }
    Ok(times)
}

fn report(name: &str, mut times: Vec<Duration>) {
    times.sort();
    let at = |q: f64| times[((times.len() - 1) as f64 * q) as usize].as_secs_f64() * 1e6;
    let mean = times.iter().sum::<Duration>().as_secs_f64() * 1e6 / times.len() as f64;
    println!(
        "{{\"transport\":\"{name}\",\"round_trips\":{},\"request_bytes\":{REQUEST},\
         \"reply_bytes\":{REPLY},\"median_us\":{:.1},\"p90_us\":{:.1},\"p99_us\":{:.1},\
         \"mean_us\":{mean:.1}}}",
        times.len(),
        at(0.5),
        at(0.9),
        at(0.99)
    );
}

fn main() -> std::io::Result<()> {
    let round_trips: usize = match std::env::args().nth(1) {
        None => 20_000,
        Some(n) => n.parse().map_err(|_| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("ROUND_TRIPS: {n:?} is not a count; give e.g. 20000"),
            )
        })?,
    };
    if round_trips == 0 {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "ROUND_TRIPS must be at least 1",
        ));
    }
    report("tcp", tcp(round_trips)?);
    report("udp", udp(round_trips)?);
    Ok(())
}
