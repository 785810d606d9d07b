// Print a free TCP port on 127.0.0.1: the first free one from argv[2] upwards, or (no argument) one the
// system picks. Lets `npm start` and `npm test` run side by side, in one clone or in several.
import { createServer } from 'node:net';

const tryPort = (port) =>
  new Promise((resolve) => {
    const s = createServer();
    s.once('error', () => resolve(null));
    s.listen(port, '127.0.0.1', () => {
      const p = s.address().port;
      s.close(() => resolve(p));
    });
  });

const from = process.argv[2] === undefined ? null : Number(process.argv[2]);
if (from === null) {
  console.log(await tryPort(0));
} else {
  for (let p = from; p < from + 100; p++) {
    const got = await tryPort(p);
    if (got) {
      console.log(got);
      process.exit(0);
    }
  }
  console.error(`no free port in ${from}..${from + 99}`);
  process.exit(1);
}
