// Print a TCP port on 127.0.0.1 that is free now (the system picks it): scripts/e2e.sh serves the
// e2e build there, so several test runs (clones side by side, or beside `npm start`) never collide.
import { createServer } from 'node:net';

const s = createServer();
s.listen(0, '127.0.0.1', () => {
  const { port } = s.address();
  s.close(() => console.log(port));
});
