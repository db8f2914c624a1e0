// The WebSocket to the bridge, reconnecting by itself: the bridge may be restarted, or started
// after the page was opened, and the page should simply pick the stream up again.

const RETRY_MIN_MS = 500;
const RETRY_MAX_MS = 5000;

export function defaultSocketUrl(location) {
  const override = new URLSearchParams(location.search).get('ws');
  if (override) return override;
  return `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/ws`;
}

export class Connection {
  // handlers: {onOpen(), onClose(retryMs), onMessage(data, receivedMs)}
  constructor(url, handlers, now) {
    this.url = url;
    this.handlers = handlers;
    this.now = now;
    this.socket = null;
    this.retryMs = RETRY_MIN_MS;
    this.timer = 0;
    this.connected = false;
  }

  open() {
    clearTimeout(this.timer);
    let ws;
    try {
      ws = new WebSocket(this.url);
    } catch (e) {
      this.scheduleRetry();
      return;
    }
    ws.binaryType = 'arraybuffer';
    this.socket = ws;
    ws.onopen = () => {
      this.connected = true;
      this.retryMs = RETRY_MIN_MS;
      this.handlers.onOpen();
    };
    // The receive time is taken first thing: it is the page's end of the latency measurement.
    ws.onmessage = (ev) => this.handlers.onMessage(ev.data, this.now());
    ws.onclose = () => {
      if (this.socket !== ws) return;
      this.socket = null;
      this.connected = false;
      this.scheduleRetry();
    };
    // An error is always followed by close, which does the retrying; nothing to do here, and
    // logging it as an error would only repeat what the browser already says.
    ws.onerror = () => {};
  }

  scheduleRetry() {
    const wait = this.retryMs;
    this.retryMs = Math.min(RETRY_MAX_MS, this.retryMs * 2);
    this.handlers.onClose(wait);
    this.timer = setTimeout(() => this.open(), wait);
  }

  send(text) {
    if (this.socket && this.socket.readyState === WebSocket.OPEN) {
      this.socket.send(text);
      return true;
    }
    return false;
  }
}
