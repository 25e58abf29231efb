#!/usr/bin/env node
// Runs the Khronos glTF Validator (npm gltf-validator, pinned in package-lock.json) on each file
// given, and prints per file one line of counts, then each error (and, with --warnings, each
// warning) with its code and JSON pointer:
//
//   out/brachur.glb: 0 errors, 2 warnings, 0 infos, 1 hints
//
// Exits 0 when no file has an error, 1 when one has, 2 for a usage problem or a file that cannot
// be read or is not glTF at all (the validator rejects it). Install it with `npm ci` here
// (tools/setup.sh does it).
//
//   node tools/validator/validate.mjs [--warnings] FILE.glb|FILE.gltf ...
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const severities = ['error', 'warning', 'info', 'hint'];

function usage(stream) {
  stream.write('usage: node tools/validator/validate.mjs [--warnings] FILE.glb|FILE.gltf ...\n');
}

async function validateFile(file) {
  const bytes = new Uint8Array(await readFile(file));
  return validator.validateBytes(bytes, {
    uri: file,
    maxIssues: 0,  // unlimited: the counts are exact
    writeTimestamp: false,
    // A .gltf's .bin files and images, next to it.
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then(
        (data) => new Uint8Array(data)),
  });
}

function plural(n, word) {
  return `${n} ${word}${n === 1 ? '' : 's'}`;
}

async function main(argv) {
  const files = [];
  let showWarnings = false;
  for (const arg of argv) {
    if (arg === '--warnings') showWarnings = true;
    else if (arg === '-h' || arg === '--help') {
      usage(process.stdout);
      return 0;
    } else if (arg.startsWith('-')) {
      process.stderr.write(`validate.mjs: unknown option ${arg}\n`);
      usage(process.stderr);
      return 2;
    } else files.push(arg);
  }
  if (files.length === 0) {
    usage(process.stderr);
    return 2;
  }
  let status = 0;
  let withErrors = 0;
  for (const file of files) {
    let report;
    try {
      report = await validateFile(file);
    } catch (error) {
      process.stdout.write(`${file}: cannot be validated: ${error}\n`);
      status = 2;
      continue;
    }
    const issues = report.issues;
    process.stdout.write(
        `${file}: ${plural(issues.numErrors, 'error')}, ${plural(issues.numWarnings, 'warning')}, ` +
        `${plural(issues.numInfos, 'info')}, ${plural(issues.numHints, 'hint')}\n`);
    for (const m of issues.messages) {
      if (m.severity === 0 || (showWarnings && m.severity === 1))
        process.stdout.write(`  ${severities[m.severity]} ${m.code}` +
                             `${m.pointer ? ' at ' + m.pointer : ''}: ${m.message}\n`);
    }
    if (issues.numErrors > 0) {
      ++withErrors;
      if (status === 0) status = 1;
    }
  }
  if (files.length > 1)
    process.stdout.write(`${plural(files.length, 'file')} validated, ${withErrors} with errors\n`);
  return status;
}

process.exitCode = await main(process.argv.slice(2));
