//! Connections as both listeners accept them: a bound on how many are open at once, and an
//! idle timeout that closes a connection on which nothing moved for a while.
//!
//! Without them, a thousand idle or slow clients exhaust the process' file descriptors and
//! every later request times out. A connection over the bound is accepted and closed at once
//! (so it does not wait in the kernel's backlog), with a warning at most once a second.

use std::future::Future;
use std::io;
use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::task::{Context, Poll};
use std::time::{Duration, Instant};
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{OwnedSemaphorePermit, Semaphore};
use tokio::time::Sleep;

/// The limits of one listener.
#[derive(Debug, Clone, Copy)]
pub struct ConnectionLimits {
    /// Connections open at once; more are closed as they arrive.
    pub max_connections: usize,
    /// A connection on which no byte was read or written for this long is closed.
    pub idle_timeout: Duration,
}

/// A listener that enforces [`ConnectionLimits`].
pub struct LimitedListener {
    listener: TcpListener,
    limits: ConnectionLimits,
    slots: Arc<Semaphore>,
    last_warning: AtomicU64,
    started: Instant,
}

impl LimitedListener {
    /// Wraps a bound listener.
    pub fn new(listener: TcpListener, limits: ConnectionLimits) -> LimitedListener {
        LimitedListener {
            listener,
            limits,
            slots: Arc::new(Semaphore::new(limits.max_connections)),
            last_warning: AtomicU64::new(0),
            started: Instant::now(),
        }
    }

    /// Its limits.
    pub fn limits(&self) -> ConnectionLimits {
        self.limits
    }

    /// The bound address.
    pub fn local_addr(&self) -> io::Result<std::net::SocketAddr> {
        self.listener.local_addr()
    }

    /// The next connection within the limits (transient accept errors are logged and retried).
    pub async fn accept(&self) -> (Guarded<TcpStream>, std::net::SocketAddr) {
        loop {
            let (tcp, addr) = match self.listener.accept().await {
                Ok(accepted) => accepted,
                Err(e) => {
                    // e.g. out of file descriptors: wait for some to close
                    tracing::warn!("accept failed: {e}");
                    tokio::time::sleep(Duration::from_millis(50)).await;
                    continue;
                }
            };
            let Ok(slot) = Arc::clone(&self.slots).try_acquire_owned() else {
                self.warn_full(addr);
                drop(tcp);
                continue;
            };
            // small answers: without TCP_NODELAY each round trip waits for a delayed ACK
            let _ = tcp.set_nodelay(true);
            return (Guarded::new(tcp, self.limits.idle_timeout, slot), addr);
        }
    }

    fn warn_full(&self, addr: std::net::SocketAddr) {
        let now = self.started.elapsed().as_secs();
        let last = self.last_warning.swap(now, Ordering::Relaxed);
        if last != now {
            tracing::warn!(
                %addr,
                max = self.limits.max_connections,
                "connection refused: the listener's connections are all in use"
            );
        }
    }
}

/// A connection that holds its slot until it closes and fails with `TimedOut` once idle.
pub struct Guarded<T> {
    io: T,
    idle: Duration,
    timer: Pin<Box<Sleep>>,
    _slot: OwnedSemaphorePermit,
}

impl<T> Guarded<T> {
    fn new(io: T, idle: Duration, slot: OwnedSemaphorePermit) -> Guarded<T> {
        Guarded {
            io,
            idle,
            timer: Box::pin(tokio::time::sleep(idle)),
            _slot: slot,
        }
    }

    /// The wrapped connection.
    pub fn get_ref(&self) -> &T {
        &self.io
    }

    fn moved(&mut self) {
        let next = tokio::time::Instant::now() + self.idle;
        self.timer.as_mut().reset(next);
    }

    /// `Pending` from the connection: an error instead when the idle timer ran out.
    fn pending_or_idle<R>(&mut self, cx: &mut Context<'_>) -> Poll<io::Result<R>> {
        match self.timer.as_mut().poll(cx) {
            Poll::Ready(()) => Poll::Ready(Err(io::Error::new(
                io::ErrorKind::TimedOut,
                "idle connection closed",
            ))),
            Poll::Pending => Poll::Pending,
        }
    }
}

impl<T: AsyncRead + Unpin> AsyncRead for Guarded<T> {
    fn poll_read(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = self.get_mut();
        match Pin::new(&mut this.io).poll_read(cx, buf) {
            Poll::Ready(r) => {
                this.moved();
                Poll::Ready(r)
            }
            Poll::Pending => this.pending_or_idle(cx),
        }
    }
}

impl<T: AsyncWrite + Unpin> AsyncWrite for Guarded<T> {
    fn poll_write(
        self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = self.get_mut();
        match Pin::new(&mut this.io).poll_write(cx, buf) {
            Poll::Ready(r) => {
                this.moved();
                Poll::Ready(r)
            }
            Poll::Pending => this.pending_or_idle(cx),
        }
    }

    fn poll_flush(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().io).poll_flush(cx)
    }

    fn poll_shutdown(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.get_mut().io).poll_shutdown(cx)
    }
}

impl tonic::transport::server::Connected for Guarded<TcpStream> {
    type ConnectInfo = <TcpStream as tonic::transport::server::Connected>::ConnectInfo;

    fn connect_info(&self) -> Self::ConnectInfo {
        self.io.connect_info()
    }
}
