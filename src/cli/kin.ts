/**
 * `npm run --silent kin -- <command>`: reads one JSON document on stdin, writes one JSON document on
 * stdout. Bad input exits with code 2, a one-line message on stderr and {"error": "..."} on stdout.
 * Commands: fk, jacobian, suvat, ik, convert (see ./commands.ts).
 */
import { runCommand } from './commands';

async function readStdin(): Promise<string> {
  const chunks: Buffer[] = [];
  for await (const chunk of process.stdin) chunks.push(chunk as Buffer);
  return Buffer.concat(chunks).toString('utf8');
}

const command = process.argv[2];
const text = await readStdin();
const { output, code, message } = runCommand(command, text);
process.stdout.write(JSON.stringify(output) + '\n');
if (message) process.stderr.write(message.replace(/\s+/g, ' ') + '\n');
process.exitCode = code;
