// Race entries are read in src/ui/race.ts (the link reader needs them too, and the ui imports nothing from the app).
export { checkRace, parseRaceEntry } from '../ui/race';
