// Behavior documents as JSON, exactly as the station serves them (include/tandem/model/json.hpp,
// docs/behavior-format.md): the YAML format's structure field for field; a parameter value that
// references a behavior parameter is {"$param": NAME}.

export type Json = null | boolean | number | string | Json[] | { [key: string]: Json };

export type Position = [number, number];
export type ContainerKind = 'state_machine' | 'concurrency' | 'priority';
export type AutonomyLevel = 'off' | 'low' | 'high' | 'full';
export const AUTONOMY_LEVELS: AutonomyLevel[] = ['off', 'low', 'high', 'full'];
export type ParameterType = 'enum' | 'number' | 'integer' | 'bool' | 'text' | 'yaml';
export const PARAMETER_TYPES: ParameterType[] = ['enum', 'number', 'integer', 'bool', 'text', 'yaml'];

export interface ParamRef {
  $param: string;
}

export interface BehaviorParameter {
  name: string;
  type: ParameterType;
  label?: string;
  hint?: string;
  default?: Json;
  min?: number;
  max?: number;
  options?: string[];
}

export interface Interface {
  outcomes: string[];
  input_keys?: string[];
  output_keys?: string[];
}

export interface Note {
  text: string;
  position: Position;
  size?: Position;
}

export interface Layout {
  outcomes?: Record<string, Position>;
  notes?: Note[];
}

export interface Condition {
  outcome: string;
  when: Record<string, string>;
}

/** The parts every container has (the root and nested ones). */
export interface ContainerBody {
  container: ContainerKind;
  initial?: string;
  conditions?: Condition[];
  layout?: Layout;
  states: StateEntry[];
}

/** One entry of a container's `states`: a state of an implementation, a nested container or an embedded behavior. */
export interface StateEntry {
  name: string;
  implementation?: string;
  behavior?: string;
  container?: ContainerKind;
  parameters?: Record<string, Json>;
  transitions?: Record<string, string>;
  autonomy?: Record<string, AutonomyLevel>;
  remapping?: Record<string, string>;
  rate?: number;
  position?: Position;
  // nested containers
  outcomes?: string[];
  input_keys?: string[];
  output_keys?: string[];
  userdata?: Record<string, Json>;
  initial?: string;
  conditions?: Condition[];
  layout?: Layout;
  states?: StateEntry[];
}

export interface BehaviorDocument {
  format: number;
  name: string;
  description: string;
  author: string;
  date?: string;
  tags?: string[];
  parameters?: BehaviorParameter[];
  interface: Interface;
  userdata?: Record<string, Json>;
  root: ContainerBody;
}

// ---- the state library (include/tandem/model/library.hpp, GET /api/states) ----

export interface ParameterSpec {
  name: string;
  type: string; // number, integer, bool, text, enum, yaml, any ...
  required: boolean;
  default?: Json;
  doc?: string;
  min?: number;
  max?: number;
  options?: string[];
}

export interface KeySpec {
  name: string;
  doc?: string;
}

export interface StateImplementation {
  name: string;
  description: string;
  origin: string;
  parameter_dependent: boolean;
  parameters: ParameterSpec[];
  outcomes: string[];
  input_keys: KeySpec[];
  output_keys: KeySpec[];
}

export interface StateLibrary {
  format: number;
  states: StateImplementation[];
}

// ---- diagnostics (docs/checks.md, model::to_json) ----

export type Severity = 'debug' | 'info' | 'warning' | 'error';

export interface Diagnostic {
  severity: Severity;
  code: string;
  message: string;
  path: string;
  file?: string;
  line?: number;
  column?: number;
}

export function isParamRef(value: unknown): value is ParamRef {
  return (
    typeof value === 'object' &&
    value !== null &&
    !Array.isArray(value) &&
    Object.keys(value).length === 1 &&
    typeof (value as Record<string, unknown>).$param === 'string'
  );
}

export function kindOf(entry: StateEntry): 'implementation' | 'container' | 'behavior' {
  if (entry.container) return 'container';
  if (entry.behavior !== undefined) return 'behavior';
  return 'implementation';
}
