/**
 * The lessons in the Vite build and dev server. `lessonInputs(root)` compiles lessons/*.md into
 * learn/*.html (git-ignored, generated) and returns them as Rollup inputs, so `vite build` bundles
 * them like any page; `lessonsPlugin()` regenerates them in the dev server whenever a lesson (or a
 * chain preset) changes, and reloads the page. A lesson with an error fails the build with its file
 * and line; in the dev server the pages show the error until it is fixed.
 */
import type { Plugin } from 'vite';
import { join, resolve } from 'node:path';
import { writeFileSync, mkdirSync } from 'node:fs';
import { compileAll, compileTeacher, errorPage, lessonFiles, LESSONS_DIR, OUTPUT_DIR, renderSite, writeSite } from './build/site';

export function lessonInputs(root: string): Record<string, string> {
  return writeSite(root, renderSite(compileAll(root), compileTeacher(root)));
}

export function lessonsPlugin(): Plugin {
  let root = process.cwd();
  return {
    name: 'kinematics-lessons',
    configResolved(config) {
      root = config.root;
    },
    configureServer(server) {
      const lessonsDir = resolve(root, LESSONS_DIR);
      const chainsDir = resolve(root, 'public', 'chains');
      server.watcher.add([lessonsDir, chainsDir]);
      const regenerate = (file: string) => {
        if (!(file.startsWith(lessonsDir) && file.endsWith('.md')) && !file.startsWith(chainsDir)) return;
        try {
          writeSite(root, renderSite(compileAll(root), compileTeacher(root)));
          server.config.logger.info(`[lessons] regenerated after a change in ${file.slice(root.length + 1)}`, { timestamp: true });
        } catch (error) {
          server.config.logger.error(`[lessons] ${(error as Error).message}`, { timestamp: true });
          const out = join(root, OUTPUT_DIR);
          mkdirSync(out, { recursive: true });
          const page = errorPage(error);
          writeFileSync(join(out, 'index.html'), page);
          for (const f of [...lessonFiles(root), 'teacher.md']) writeFileSync(join(out, `${f.replace(/\.md$/, '').replace(/^\d+[-_]/, '')}.html`), page);
        }
        server.ws.send({ type: 'full-reload' });
      };
      server.watcher.on('change', regenerate);
      server.watcher.on('add', regenerate);
      server.watcher.on('unlink', regenerate);
    },
  };
}
